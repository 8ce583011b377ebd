// Walking direction and straight steady segments (see walk_path.hpp). Offline.
#include "design/mocap/walk_path.hpp"

#include <algorithm>
#include <cmath>

namespace forcebot::mocap {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

double AngleBetween(double ax, double az, double bx, double bz) {
  return std::fabs(std::atan2(ax * bz - az * bx, ax * bx + az * bz));
}

struct Run {
  std::size_t first = 0, last = 0;
  double ux = 0, uz = 0, speed_sum = 0;  // sums of unit headings and speeds
  std::size_t n = 0;
  void Add(std::size_t k, double vx, double vz) {
    const double s = std::hypot(vx, vz);
    if (n == 0) first = k;
    last = k;
    ux += vx / s;
    uz += vz / s;
    speed_sum += s;
    ++n;
  }
  double Speed() const { return speed_sum / static_cast<double>(n); }
};

WalkStretch Close(const std::vector<double>& t, const Run& r, const std::string& kind) {
  WalkStretch s;
  s.first = r.first;
  s.last = r.last;
  s.begin_s = t[r.first];
  s.end_s = t[r.last];
  s.heading_deg = r.n ? std::atan2(r.uz, r.ux) / kDeg : 0.0;
  s.speed_mps = r.n ? r.Speed() : 0.0;
  s.kind = kind;
  return s;
}

// Merges neighbouring left-out stretches of the same kind.
void Push(std::vector<WalkStretch>& out, WalkStretch s) {
  if (!out.empty() && out.back().kind == s.kind && s.kind != "straight steady walking" &&
      out.back().last + 1 == s.first) {
    out.back().last = s.last;
    out.back().end_s = s.end_s;
    return;
  }
  out.push_back(std::move(s));
}

}  // namespace

void PathVelocity(const std::vector<double>& t, const std::vector<double>& x, const std::vector<double>& z,
                  double window_s, std::vector<double>& vx, std::vector<double>& vz) {
  const std::size_t n = t.size();
  vx.assign(n, 0.0);
  vz.assign(n, 0.0);
  if (n < 2) return;
  const double dt = (t.back() - t.front()) / static_cast<double>(n - 1);
  const auto h = static_cast<std::size_t>(std::max(1.0, std::round(0.5 * window_s / dt)));
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t a = k > h ? k - h : 0, b = std::min(n - 1, k + h);
    vx[k] = (x[b] - x[a]) / (t[b] - t[a]);
    vz[k] = (z[b] - z[a]) / (t[b] - t[a]);
  }
}

std::vector<WalkStretch> WalkStretches(const std::vector<double>& t, const std::vector<double>& x,
                                       const std::vector<double>& z, const WalkPathParams& p) {
  std::vector<double> vx, vz;
  PathVelocity(t, x, z, p.window_s, vx, vz);
  std::vector<WalkStretch> out;
  Run run, still;
  // Why the current run ended: the reason the next stretch (if left out) gets.
  auto end_run = [&](const std::string& why) {
    if (run.n == 0) return;
    const bool long_enough = t[run.last] - t[run.first] >= p.min_segment_s;
    Push(out, Close(t, run, long_enough ? "straight steady walking" : why));
    run = Run{};
  };
  for (std::size_t k = 0; k < t.size(); ++k) {
    const double s = std::hypot(vx[k], vz[k]);
    if (!(s >= p.min_speed_mps)) {
      end_run("too short");
      if (still.n == 0) still.first = k;
      still.last = k;
      ++still.n;
      continue;
    }
    if (still.n) {
      Push(out, Close(t, still, "standing"));
      still = Run{};
    }
    if (run.n) {
      const bool turns = AngleBetween(vx[k], vz[k], run.ux, run.uz) > p.heading_tol_deg * kDeg;
      const bool speed_changes = std::fabs(s - run.Speed()) > p.speed_tol * run.Speed();
      if (turns || speed_changes) end_run(turns ? "turn" : "speed change");
    }
    run.Add(k, vx[k], vz[k]);
  }
  end_run("too short");
  if (still.n) Push(out, Close(t, still, "standing"));
  return out;
}

double SnapHeading(double h, const WalkPathParams& p, bool& snapped) {
  snapped = false;
  const double axis = std::round(h / (0.5 * kPi)) * (0.5 * kPi);
  if (std::fabs(h - axis) <= p.snap_deg * kDeg) {
    snapped = true;
    return axis;
  }
  return h;
}

}  // namespace forcebot::mocap
