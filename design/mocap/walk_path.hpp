// Walking direction and straight, steady walking segments from a body point's path in the lab's
// horizontal plane (lab X and Z; lab Y is up, as OpenSim writes it). Offline, on a whole record.
// Velocity: v(k) = (p(k+h) - p(k-h)) / (t(k+h) - t(k-h)) with h = window_s / 2, shortened at the ends.
// A frame walks when |v| >= min_speed_mps. A segment is a run of walking frames whose heading stays
// within heading_tol_deg of the run's mean heading and whose speed stays within speed_tol of the run's
// mean speed; runs shorter than min_segment_s, standing, turns and speed changes are left out, each
// with its reason. Units: s, m, m/s, degrees in the outputs.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace forcebot::mocap {

// Stated physical tolerances, not fitted to any trial:
struct WalkPathParams {
  // A stride lasts 0.9-1.3 s at walking speeds; averaging over about one stride removes the pelvis's
  // within-stride sway (a few cm sideways, +-0.1 m/s forward) and leaves heading and mean speed.
  double window_s = 1.0;
  // The slowest walking in gait studies is about 0.4 m/s; below 0.3 m/s a body point is standing or
  // shuffling, not walking.
  double min_speed_mps = 0.3;
  // A straight path wanders by a few degrees once the sway is averaged out; a turn changes heading by
  // 90-180 degrees within one or two steps. 15 degrees lies between the two.
  double heading_tol_deg = 15.0;
  // Stride-to-stride speed varies by a few % in steady walking; starting and stopping change it by
  // far more within a step. 25 % of the segment's mean speed lies between the two.
  double speed_tol = 0.25;
  // Shorter than the shortest stride (about 0.9 s at a fast walk, less 0.1 s for the window's ends)
  // cannot hold a whole gait cycle.
  double min_segment_s = 0.8;
  // Labs lay walkways and treadmills along a lab axis. A heading within this of a lab axis is taken as
  // that axis: the projection error is 1 - cos(10 deg) = 1.5 %, below the uncertainty of the speed
  // estimate, and the foot-axis heading of a treadmill trial scatters by a few degrees (out-toeing).
  double snap_deg = 10.0;
};

struct WalkStretch {
  std::size_t first = 0, last = 0;  // frames, inclusive
  double begin_s = 0, end_s = 0;
  double heading_deg = 0;           // mean heading, lab frame: 0 = +X, 90 = +Z
  double speed_mps = 0;             // mean smoothed speed
  std::string kind;                 // "straight steady walking", "standing", "turn", "speed change", "too short"
};

// Smoothed horizontal velocity of a path (see the top of this file).
void PathVelocity(const std::vector<double>& t_s, const std::vector<double>& x_m, const std::vector<double>& z_m,
                  double window_s, std::vector<double>& vx_mps, std::vector<double>& vz_mps);

// Every frame in exactly one stretch, in time order.
std::vector<WalkStretch> WalkStretches(const std::vector<double>& t_s, const std::vector<double>& x_m,
                                       const std::vector<double>& z_m, const WalkPathParams& params);

// The heading snapped to the nearest lab axis when within params.snap_deg; radians in and out.
double SnapHeading(double heading_rad, const WalkPathParams& params, bool& snapped);

// Horizontal rotation lab -> walking frame: x' = x cos h + z sin h (forward), z' = -x sin h + z cos h
// (the walker's right, as lab +Z is when walking along +X).
inline void ToWalkingFrame(double cos_h, double sin_h, double& x, double& z) {
  const double xf = x * cos_h + z * sin_h;
  z = -x * sin_h + z * cos_h;
  x = xf;
}

}  // namespace forcebot::mocap
