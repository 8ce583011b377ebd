// The tracking delay (tracking_delay.hpp): cross-correlation over lags, pooled over channels and segments.
#include "design/replay/tracking_delay.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "control/common/input_error.hpp"

namespace forcebot::replay {

namespace {

// Sums over k = b .. e-1-L of c_k and m_{k+L}: what rho(L) needs.
struct LagSums {
  double cov = 0, var_c = 0, var_m = 0;
  void Add(const LagSums& o) {
    cov += o.cov;
    var_c += o.var_c;
    var_m += o.var_m;
  }
  double Rho() const { return var_c > 0 && var_m > 0 ? cov / std::sqrt(var_c * var_m) : -2.0; }
};

LagSums SumsAt(const std::vector<double>& c, const std::vector<double>& m, std::size_t b, std::size_t e,
               std::size_t L) {
  const std::size_t n = e - b - L;
  double sc = 0, sm = 0;
  for (std::size_t k = b; k + L < e; ++k) {
    sc += c[k];
    sm += m[k + L];
  }
  const double mc = sc / static_cast<double>(n), mm = sm / static_cast<double>(n);
  LagSums s;
  for (std::size_t k = b; k + L < e; ++k) {
    const double dc = c[k] - mc, dm = m[k + L] - mm;
    s.cov += dc * dm;
    s.var_c += dc * dc;
    s.var_m += dm * dm;
  }
  return s;
}

// The sums at lag L of every channel together.
LagSums ChannelSumsAt(const std::vector<DelayChannel>& channels, std::size_t b, std::size_t e, std::size_t L) {
  LagSums s;
  for (const DelayChannel& ch : channels) s.Add(SumsAt(ch.command, ch.measured, b, e, L));
  return s;
}

// The lag (in samples, fractional) of the largest rho, refined by a parabola through its neighbours.
double PeakLag(const std::vector<double>& rho, double& peak) {
  std::size_t best = 0;
  for (std::size_t i = 1; i < rho.size(); ++i)
    if (rho[i] > rho[best]) best = i;
  peak = rho[best];
  double lag = static_cast<double>(best);
  if (best > 0 && best + 1 < rho.size()) {
    const double a = rho[best - 1], b = rho[best], c = rho[best + 1];
    const double den = a - 2 * b + c;
    if (den < 0) lag += 0.5 * (a - c) / den;
  }
  return lag;
}

double Median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

void CheckInputs(const std::vector<DelayChannel>& channels, double dt_s, double max_lag_s) {
  if (channels.empty()) throw InputError("EstimateDelay: no channel");
  for (const DelayChannel& ch : channels)
    if (ch.command.size() != ch.measured.size() || ch.command.size() != channels[0].command.size())
      throw InputError("EstimateDelay: command and measured series differ in length");
  if (!(dt_s > 0) || !(max_lag_s > 0)) throw InputError("EstimateDelay: dt_s and max_lag_s must be positive");
}

}  // namespace

DelayEstimate EstimateDelay(const std::vector<DelayChannel>& channels, const SampleSegments& segments, double dt_s,
                            double max_lag_s, double min_std) {
  CheckInputs(channels, dt_s, max_lag_s);
  const std::size_t n = channels[0].command.size();
  const auto max_lag = static_cast<std::size_t>(std::lround(max_lag_s / dt_s));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  DelayEstimate d;
  d.pooled_ms = d.min_ms = d.median_ms = d.max_ms = nan;
  std::vector<LagSums> pooled(max_lag + 1);
  for (const auto& [b, e] : segments) {
    if (e > n || b >= e || e - b < 4 * std::max<std::size_t>(1, max_lag)) continue;
    const LagSums s0 = ChannelSumsAt(channels, b, e, 0);
    const double samples = static_cast<double>((e - b) * channels.size());
    if (std::sqrt(s0.var_c / samples) < min_std) continue;
    std::vector<double> rho(max_lag + 1, -2.0);
    for (std::size_t L = 0; L <= max_lag; ++L) {
      const LagSums s = L == 0 ? s0 : ChannelSumsAt(channels, b, e, L);
      rho[L] = s.Rho();
      pooled[L].Add(s);
    }
    double peak = 0;
    d.segment_ms.push_back(PeakLag(rho, peak) * dt_s * 1e3);
  }
  d.segments = d.segment_ms.size();
  if (d.segments == 0) return d;
  std::vector<double> rho(max_lag + 1, -2.0);
  for (std::size_t L = 0; L <= max_lag; ++L) rho[L] = pooled[L].Rho();
  d.pooled_ms = PeakLag(rho, d.pooled_correlation) * dt_s * 1e3;
  d.min_ms = *std::min_element(d.segment_ms.begin(), d.segment_ms.end());
  d.max_ms = *std::max_element(d.segment_ms.begin(), d.segment_ms.end());
  d.median_ms = Median(d.segment_ms);
  return d;
}

DelayEstimate EstimateDelay(const std::vector<double>& command, const std::vector<double>& measured,
                            const SampleSegments& segments, double dt_s, double max_lag_s, double min_std) {
  return EstimateDelay({DelayChannel{command, measured}}, segments, dt_s, max_lag_s, min_std);
}

SampleSegments SegmentsAwayFromChanges(const std::vector<bool>& flag, std::size_t window) {
  const std::size_t n = flag.size();
  std::vector<bool> near(n, false);
  for (std::size_t i = 1; i < n; ++i) {
    if (flag[i] == flag[i - 1]) continue;
    const std::size_t a = i > window ? i - window : 0, b = std::min(n, i + window + 1);
    for (std::size_t k = a; k < b; ++k) near[k] = true;
  }
  SampleSegments out;
  std::size_t i = 0;
  while (i < n) {
    if (!flag[i] || near[i]) {
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j < n && flag[j] && !near[j]) ++j;
    out.emplace_back(i, j);
    i = j;
  }
  return out;
}

}  // namespace forcebot::replay
