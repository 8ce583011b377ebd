// The gait-scaled slow walker (`replay --bed scaled`): a real trial reshaped to the stride length, cadence and
// ground reaction forces a person uses at a commanded (slower) speed, instead of the trial slowed K times in
// time (`--bed stretch`: stride kept, stance and swing K times longer, GRF magnitudes kept, so every step's
// braking and propulsive impulse is K times a slow walker's). Built once before the loop (allocates).
// Units: m, s, m/s, N. Feet, frames and channels as UserMotion (user_motion.hpp).
//
// Stride and cadence: the walk ratio W = step length / cadence [m per (steps/min)] is constant over walking
// speeds for one person (Sekiya & Nagasaki 1998, "Reproducibility of the walking patterns of normal young adults:
// test-retest reliability of the walk ratio (step-length/step-rate)", Gait & Posture 7:225-227): stride length
// grows with the square root of speed (cf. the power-law stride-speed relations of Grieve & Gear 1966, Ergonomics
// 9:379-399, with this exponent). It is the subject's own, measured from
// the trial (W = (L / 2) / (120 / T), stride L = v T at the trial's speed v and cycle time T), so
//   step(v') = sqrt(60 W v'),  cadence(v') = sqrt(60 v' / W) [steps/min],  stride L' = 2 step,  T' = 120 / cadence
// (Murakami & Otaka 2017, J Phys Ther Sci 29:722-725: the constancy breaks below about 1 m/s, where people take
// longer steps at a lower cadence than it predicts; the law here is then a lower bound on stride and cycle time.)
//
// Reshaping (Hof 1996, "Scaling gait data to body size", Gait & Posture 4:222-223: lengths by one factor, times
// by another, everything else by its dimensions). With the time rate a = T / T' (trial seconds per walker second)
// and the length scale b = L' / L:
//   tau(t) = tau_0 + a (t - tau_0)                           the trial's clock under the walker's
//   x'(t) = x_c + b (x(tau) - x_c),  vx' = a b vx,  ax' = a^2 b ax     (x_c: the trial's mean foot x)
//   z'(t) = z(tau),                  vz' = a vz,    az' = a^2 az       (foot clearance kept)
// so the stance foot slides at a b v = L' / T' = v' and each phase keeps its share of the cycle (the swing lasts
// T' times the trial's swing fraction).
// Ground reaction forces, from the same scaling of the body's motion: a horizontal force is a mass times a
// horizontal acceleration, so
//   grf_x' = a^2 b grf_x          and every step's impulse integral grf_x' dt = (a b) integral grf_x dtau = (v'/v) x
// the trial's (the body's speed swings in proportion to its speed). Vertically the load is the body weight
// around which the body's vertical acceleration moves it; an inverted pendulum of leg length l loads the leg with
// m g - m v^2 / l, so the dynamic part scales with the Froude number v^2 / (g l) (Hof 1996):
//   F_share,f = W_b F_z,f / (F_z,r + F_z,l)                  the foot's share of the body weight W_b = m g
//   grf_z'   = F_share,f + (v'/v)^2 (grf_z - F_share,f)      summed over the feet: W_b + (v'/v)^2 (F_total - W_b)
// where both feet's vertical forces are known (each foot on a plate or in swing); elsewhere (a foot standing
// off the plates, overground trials) grf_z is kept, and the placement's weight share covers the foot off the plate.
#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "design/sim/user_motion.hpp"

namespace forcebot::sim {

struct GaitAtSpeed {
  double speed_mps = 0;
  double step_m = 0, stride_m = 0;
  double cadence_steps_per_min = 0;
  double cycle_s = 0;
};

// W = step / cadence from a stride (m) and its cycle time (s); the gait at speed v' for a walk ratio W (above).
double WalkRatio(double stride_m, double cycle_s);
GaitAtSpeed GaitFromWalkRatio(double walk_ratio_m_per_step_per_min, double speed_mps);

// The commanded speeds a trial can be reshaped to, as fractions of its own speed: below it the walker slows
// from a real stride; far above it the walk ratio stops holding (the walk-to-run transition).
constexpr double kGaitScaleMinSpeedMps = 0.1, kGaitScaleMaxSpeedFraction = 1.5;

struct GaitScaling {
  GaitAtSpeed source, target;       // the trial's gait (measured) and the walker's (the walk-ratio law)
  double walk_ratio_m_per_step_per_min = 0;
  double time_rate = 1;             // a = T / T'
  double length_scale = 1;          // b = L' / L
  double force_x_scale = 1;         // a^2 b
  double force_z_dynamic_scale = 1; // (v'/v)^2
  double body_weight_N = 0;         // W_b = subject mass x g
  double swing_source_s = 0;        // median whole swing of the trial (both feet)
  double swing_target_s = 0;        // the same / a
  double stance_fraction = 0;       // median stance / cycle of the trial
};

// Measures the trial's cycle (median interval between successive heel strikes, both feet; for a trial too short
// for one, its median whole stance plus its median whole swing), its median whole swing and stance, and plans the
// reshaping to target_speed_mps. Throws forcebot::InputError (ValidateUserMotion; neither a whole cycle nor a
// whole stance and swing; a trial speed of 0; a target outside [kGaitScaleMinSpeedMps,
// kGaitScaleMaxSpeedFraction x the trial's speed]).
GaitScaling PlanGaitScaling(const UserMotion& motion, double target_speed_mps, double gravity_mps2 = 9.81);

// One point's kinematics on the trial's uniform time base (treadmill frame, rig axes): a foot's reference point,
// or another point of the same trial (its heel and toe markers).
struct PointKinematics {
  std::vector<double> x_m, z_m, vx_mps, vz_mps, ax_mps2, az_mps2;
};
// The six kinematic channels of a point-like struct (FootMotion, mocap::PointTrack: the same field names), copied
// out and moved back in.
template <class Point>
PointKinematics KinematicsOf(const Point& p) {
  return {p.x_m, p.z_m, p.vx_mps, p.vz_mps, p.ax_mps2, p.az_mps2};
}
template <class Point>
PointKinematics TakeKinematics(Point& p) {  // moved out: p's channels are left empty
  return {std::move(p.x_m), std::move(p.z_m), std::move(p.vx_mps), std::move(p.vz_mps), std::move(p.ax_mps2),
          std::move(p.az_mps2)};
}
template <class Point>
void MoveKinematicsInto(PointKinematics&& k, Point& p) {
  p.x_m = std::move(k.x_m);
  p.z_m = std::move(k.z_m);
  p.vx_mps = std::move(k.vx_mps);
  p.vz_mps = std::move(k.vz_mps);
  p.ax_mps2 = std::move(k.ax_mps2);
  p.az_mps2 = std::move(k.az_mps2);
}

// Samples after reshaping n_in input samples (the trial's spacing kept: a faster walker has fewer).
std::size_t ScaledSampleCount(std::size_t n_in, const GaitScaling& plan);
// x_c: the trial's mean foot x (both feet), about which lengths are scaled.
double ScalingCentre(const UserMotion& motion);
// A point reshaped as planned (above: x about x_c by b, times by a), on the trial's sample spacing from its first
// sample. ScaleGait applies it to each foot; other points of the same trial use the same x_c so they stay where
// they were relative to the feet. Throws forcebot::InputError for channels of unequal length or < 2 samples.
PointKinematics ReshapePoint(const PointKinematics& in, const GaitScaling& plan, double x_c);

// The trial reshaped as planned (above), on the trial's sample spacing from its first sample; walking speed =
// the target's; source names the reshaping.
UserMotion ScaleGait(const UserMotion& motion, const GaitScaling& plan);

// "gait-scaled to 0.400 m/s: stride 0.83 m, cycle 2.08 s, swing 0.83 s (trial 1.13 m/s: 1.40 m, 1.24 s)".
std::string GaitScalingSummary(const GaitScaling& plan);

}  // namespace forcebot::sim
