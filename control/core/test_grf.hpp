// Test support (not part of the library): reads the vertical and fore-aft ground reaction forces of both feet
// from an OpenSim .mot file of the shipped trials (data/mocap), for the gait-phase and speed-estimator tests.
// Lab frame +X forward, +Y up (data/mocap/SOURCE.md); the force is the one on the foot, in N.
#pragma once

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "control/common/rig_axes.hpp"

namespace forcebot::control::test {

struct GrfSample {
  double t_s = 0.0;
  PerFoot<double> fx_N{};  // lab x (forward), on the foot
  PerFoot<double> fy_N{};  // lab y (up), on the foot
};

// columns: the names of right vx, right vy, left vx, left vy.
inline std::vector<GrfSample> ReadGrf(const std::string& path, const std::string& rx, const std::string& ry,
                                      const std::string& lx, const std::string& ly) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot open");
  std::string line;
  while (std::getline(f, line) && line.rfind("endheader", 0) != 0) {
  }
  if (!std::getline(f, line)) throw std::runtime_error(path + ": no column header after endheader");
  std::vector<std::string> names;
  {
    std::istringstream h(line);
    std::string n;
    while (h >> n) names.push_back(n);
  }
  auto col = [&](const std::string& n) {
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == n) return i;
    throw std::runtime_error(path + ": no column " + n);
  };
  const std::size_t c[4] = {col(rx), col(ry), col(lx), col(ly)};
  std::vector<GrfSample> out;
  while (std::getline(f, line)) {
    std::istringstream r(line);
    std::vector<double> v;
    double x;
    while (r >> x) v.push_back(x);
    if (v.size() < names.size()) continue;
    GrfSample s;
    s.t_s = v[0];
    s.fx_N[Foot::kRight] = v[c[0]];
    s.fy_N[Foot::kRight] = v[c[1]];
    s.fx_N[Foot::kLeft] = v[c[2]];
    s.fy_N[Foot::kLeft] = v[c[3]];
    out.push_back(s);
  }
  return out;
}

// Linear interpolation of the samples at t (clamped to the ends).
inline GrfSample GrfAt(const std::vector<GrfSample>& g, double t_s) {
  if (t_s <= g.front().t_s) return g.front();
  if (t_s >= g.back().t_s) return g.back();
  std::size_t lo = 0, hi = g.size() - 1;
  while (hi - lo > 1) {
    const std::size_t mid = (lo + hi) / 2;
    (g[mid].t_s <= t_s ? lo : hi) = mid;
  }
  const double u = (t_s - g[lo].t_s) / (g[hi].t_s - g[lo].t_s);
  GrfSample s;
  s.t_s = t_s;
  for (Foot i : kFeet) {
    s.fx_N[i] = g[lo].fx_N[i] + u * (g[hi].fx_N[i] - g[lo].fx_N[i]);
    s.fy_N[i] = g[lo].fy_N[i] + u * (g[hi].fy_N[i] - g[lo].fy_N[i]);
  }
  return s;
}

inline std::vector<GrfSample> ReadSubject01Grf() {
  return ReadGrf(std::string(FORCEBOT_SOURCE_DIR) + "/data/mocap/opensim_gait2392_subject01/subject01_walk1_grf.mot",
                 "ground_force_vx", "ground_force_vy", "1_ground_force_vx", "1_ground_force_vy");
}

}  // namespace forcebot::control::test
