// The user's lumped mass from a quiet-standing stretch (see user_mass.hpp for the rules).
#include "design/fit/user_mass.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "control/common/input_error.hpp"

namespace forcebot::fit {

namespace {

const char* const kColumns[] = {"t_s",      "fault",    "r_phase", "l_phase", "r_fz_N",
                                "l_fz_N",   "r_vx_mps", "r_vz_mps", "l_vx_mps", "l_vz_mps"};

std::string Num(double a, int dec) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", dec, a);
  return buf;
}

// Centred moving average of x over +-half rows (shorter at the ends).
std::vector<double> MovingMean(const std::vector<double>& x, std::size_t half) {
  const std::size_t n = x.size();
  std::vector<double> cs(n + 1, 0.0), out(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) cs[i + 1] = cs[i] + x[i];
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t a = i >= half ? i - half : 0, b = std::min(n, i + half + 1);
    out[i] = (cs[b] - cs[a]) / static_cast<double>(b - a);
  }
  return out;
}

// Stillness per row: 1 where the moving average (+-half rows) of |v| of each of the four platform velocities stays
// under max_platform_speed_mps.
std::vector<double> Stillness(const runtime::RigLogTable& log, std::size_t half, const UserMassOptions& o) {
  const std::size_t n = log.rows;
  std::vector<double> still(n, 1.0);
  for (const char* c : {"r_vx_mps", "r_vz_mps", "l_vx_mps", "l_vz_mps"}) {
    const auto& v = log.Column(c);
    std::vector<double> av(n);
    for (std::size_t i = 0; i < n; ++i) av[i] = std::isfinite(v[i]) ? std::fabs(v[i]) : 1e9;
    const std::vector<double> m = MovingMean(av, half);
    for (std::size_t i = 0; i < n; ++i)
      if (!(m[i] < o.max_platform_speed_mps)) still[i] = 0.0;
  }
  return still;
}

// The rows that may be quiet standing: both feet in stance, no fault, the platforms still, a finite total force.
struct StandingRows {
  std::vector<double> F;             // r_fz_N + l_fz_N
  std::vector<std::uint8_t> candidate;
  std::size_t stance = 0, still = 0;  // rows in double stance; of them, still
};

StandingRows FindStandingRows(const runtime::RigLogTable& log, const std::vector<double>& still) {
  const std::size_t n = log.rows;
  const auto& fault = log.Column("fault");
  const auto& rp = log.Column("r_phase");
  const auto& lp = log.Column("l_phase");
  const auto& fzr = log.Column("r_fz_N");
  const auto& fzl = log.Column("l_fz_N");
  StandingRows s;
  s.F.assign(n, 0.0);
  s.candidate.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    s.F[i] = fzr[i] + fzl[i];
    const bool stance = rp[i] == 1.0 && lp[i] == 1.0 && fault[i] == 0.0;
    s.stance += stance;
    s.still += stance && still[i] > 0;
    s.candidate[i] = stance && still[i] > 0 && std::isfinite(s.F[i]);
  }
  return s;
}

// Quiet rows: the windowed (+-half rows) std of F within each candidate run under max_force_std_N. longest: the
// longest candidate run, in rows.
std::vector<std::uint8_t> QuietRows(const StandingRows& s, std::size_t half, const UserMassOptions& o,
                                    std::size_t& longest) {
  const std::vector<double>& F = s.F;
  const std::size_t n = F.size();
  std::vector<std::uint8_t> quiet(n, 0);
  longest = 0;
  for (std::size_t i = 0; i < n;) {
    if (!s.candidate[i]) {
      ++i;
      continue;
    }
    std::size_t e = i;
    while (e < n && s.candidate[e]) ++e;
    longest = std::max(longest, e - i);
    std::vector<double> cs(e - i + 1, 0.0), cs2(e - i + 1, 0.0);
    for (std::size_t k = i; k < e; ++k) {
      cs[k - i + 1] = cs[k - i] + F[k];
      cs2[k - i + 1] = cs2[k - i] + F[k] * F[k];
    }
    for (std::size_t k = i; k < e; ++k) {
      const std::size_t a = (k - i) >= half ? k - i - half : 0, b = std::min(e - i, k - i + half + 1);
      const double m = static_cast<double>(b - a);
      const double mean = (cs[b] - cs[a]) / m;
      const double var = std::max(0.0, (cs2[b] - cs2[a]) / m - mean * mean);
      quiet[k] = std::sqrt(var) < o.max_force_std_N;
    }
    i = e;
  }
  return quiet;
}

// The longest run of flagged rows: its first row and length (0 when none).
std::pair<std::size_t, std::size_t> LongestRun(const std::vector<std::uint8_t>& flag) {
  const std::size_t n = flag.size();
  std::size_t best_a = 0, best_len = 0;
  for (std::size_t i = 0; i < n;) {
    if (!flag[i]) {
      ++i;
      continue;
    }
    std::size_t e = i;
    while (e < n && flag[e]) ++e;
    if (e - i > best_len) {
      best_len = e - i;
      best_a = i;
    }
    i = e;
  }
  return {best_a, best_len};
}

// Why no quiet-standing stretch was long enough, the first reason that applies.
std::string WhyNotQuiet(const StandingRows& s, std::size_t longest_candidate, double dt_s, const UserMassOptions& o) {
  if (s.stance == 0) return "no row has both feet in stance with fault = 0";
  if (s.still == 0)
    return "the platforms never stand still in double stance (moving average of |v| >= " +
           Num(o.max_platform_speed_mps, 3) + " m/s): is the walking speed 0?";
  if (static_cast<double>(longest_candidate) * dt_s < o.min_duration_s)
    return "the longest still double-stance stretch lasts " + Num(static_cast<double>(longest_candidate) * dt_s, 2) +
           " s";
  return "the vertical force varies too much (windowed std >= " + Num(o.max_force_std_N, 1) + " N)";
}

// The standard error of the mean of F over [a, a + len) by batch means (10 batches), in kg.
double BatchMeansSemKg(const std::vector<double>& F, std::size_t a, std::size_t len, double g_mps2) {
  constexpr int kBatches = 10;
  double bm[kBatches];
  const std::size_t per = len / kBatches;
  double bmean = 0;
  for (int b = 0; b < kBatches; ++b) {
    double acc = 0;
    for (std::size_t k = 0; k < per; ++k) acc += F[a + static_cast<std::size_t>(b) * per + k];
    bm[b] = acc / static_cast<double>(per);
    bmean += bm[b] / kBatches;
  }
  double bv = 0;
  for (double v : bm) bv += (v - bmean) * (v - bmean);
  bv /= (kBatches - 1);
  return std::sqrt(bv / kBatches) / g_mps2;
}

}  // namespace

UserMassFit FitUserMass(const runtime::RigLogTable& log, const UserMassOptions& o) {
  for (const char* c : kColumns) log.Column(c);  // throws naming the file and column
  if (!(o.min_duration_s > 0 && o.window_s > 0 && o.g_mps2 > 0))
    throw InputError("user mass: min_duration_s, window_s and g must be > 0");
  const double T = log.dt_s;
  const auto& t = log.Column("t_s");
  const std::size_t half = std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(0.5 * o.window_s / T)));
  const StandingRows standing = FindStandingRows(log, Stillness(log, half, o));
  const std::vector<double>& F = standing.F;
  std::size_t longest_cand = 0;
  const auto [best_a, best_len] = LongestRun(QuietRows(standing, half, o, longest_cand));
  const double best_s = static_cast<double>(best_len) * T;
  if (best_s < o.min_duration_s)
    throw InputError(log.path + ": no quiet-standing stretch of at least " + Num(o.min_duration_s, 1) +
                     " s (longest quiet stretch " + Num(best_s, 2) + " s): " + WhyNotQuiet(standing, longest_cand, T, o) +
                     "; record the user standing still on both platforms");
  UserMassFit r;
  r.source = log.path;
  r.samples = best_len;
  r.t_start_s = t[best_a];
  r.t_end_s = t[best_a + best_len - 1];
  r.duration_s = best_s;
  double s = 0, s2 = 0;
  for (std::size_t k = best_a; k < best_a + best_len; ++k) {
    s += F[k];
    s2 += F[k] * F[k];
  }
  const double mean = s / static_cast<double>(best_len);
  if (-mean < o.min_load_N)
    throw InputError(log.path + ": the quiet stretch " + Num(r.t_start_s, 2) + "-" + Num(r.t_end_s, 2) +
                     " s carries no user (sum of f_z = " + Num(mean, 1) + " N; a standing user gives f_z < -" +
                     Num(o.min_load_N, 0) + " N)");
  r.mass_kg = -mean / o.g_mps2;
  r.mass_spread_kg = std::sqrt(std::max(0.0, s2 / static_cast<double>(best_len) - mean * mean)) / o.g_mps2;
  r.mass_sem_kg = BatchMeansSemKg(F, best_a, best_len, o.g_mps2);
  r.mass_ci95_kg = 2.262 * r.mass_sem_kg;
  r.message = "user mass " + Num(r.mass_kg, 2) + " kg +- " + Num(r.mass_ci95_kg, 2) + " kg (95 %) from " +
              Num(r.duration_s, 2) + " s of quiet standing at " + Num(r.t_start_s, 2) + "-" + Num(r.t_end_s, 2) +
              " s (sway " + Num(r.mass_spread_kg, 2) + " kg rms)";
  return r;
}

UserMassFit FitUserMassFromLog(const std::string& path, const UserMassOptions& options) {
  runtime::RigLogReadOptions ro;
  ro.required.assign(std::begin(kColumns), std::end(kColumns));
  return FitUserMass(runtime::ReadRigLogCsv(path, ro), options);
}

}  // namespace forcebot::fit
