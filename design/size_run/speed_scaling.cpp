// A trial reshaped to another walking speed (see speed_scaling.hpp).
#include "design/size_run/speed_scaling.hpp"

#include <algorithm>
#include <cstdio>
#include <utility>

#include "control/common/input_error.hpp"
#include "design/sim/gait_scaling.hpp"
#include "design/sim/user_motion.hpp"

namespace forcebot::sizing {

namespace {

void MoveFoot(sim::FootMotion&& m, mocap::FootTrack& track) {
  track.t_s = std::move(m.t_s);
  sim::MoveKinematicsInto(sim::TakeKinematics(m), track);
  track.grf_x_N = std::move(m.grf_x_N);
  track.grf_z_N = std::move(m.grf_z_N);
  track.grf_valid = std::move(m.grf_valid);
  track.stance = std::move(m.stance);
}

}  // namespace

mocap::Trial ScaleTrialToSpeed(const mocap::Trial& trial, double target_speed_mps, SpeedScaling& scaling) {
  const sim::UserMotion motion = sim::UserMotionFromTrial(trial);
  sim::GaitScaling plan;
  try {
    plan = sim::PlanGaitScaling(motion, target_speed_mps);
  } catch (const InputError& e) {
    char speed[32];
    std::snprintf(speed, sizeof speed, "%.3f", target_speed_mps);
    throw InputError(trial.markers_file + ": walking speed " + speed + " m/s for sizing: " + e.what());
  }
  sim::UserMotion scaled = sim::ScaleGait(motion, plan);
  const double x_c = sim::ScalingCentre(motion);

  mocap::Trial out = trial;
  MoveFoot(std::move(scaled.foot[0]), out.right);
  MoveFoot(std::move(scaled.foot[1]), out.left);
  for (mocap::FootTrack* f : {&out.right, &out.left}) {
    sim::MoveKinematicsInto(sim::ReshapePoint(sim::KinematicsOf(f->heel), plan, x_c), f->heel);
    sim::MoveKinematicsInto(sim::ReshapePoint(sim::KinematicsOf(f->toe), plan, x_c), f->toe);
  }
  // The trial's clock under the walker's: tau = tau_0 + a (t - tau_0), so an event at tau is at
  // t = tau_0 + (tau - tau_0) / a; those past the reshaped record's end are dropped.
  const double t0 = trial.right.t_s.front(), t_end = out.right.t_s.back();
  const auto retime = [&](std::vector<mocap::GaitEvent>& events) {
    std::vector<mocap::GaitEvent> kept;
    for (mocap::GaitEvent e : events) {
      e.t_s = t0 + (e.t_s - t0) / plan.time_rate;
      if (e.t_s <= t_end) kept.push_back(e);
    }
    events = std::move(kept);
  };
  retime(out.events);
  retime(out.kinematic_events);
  out.duration_s = t_end - out.t0_s;
  out.walking_speed_mps = plan.target.speed_mps;
  char speed[64];
  std::snprintf(speed, sizeof speed, " (reshaped to %.3f m/s from %.3f m/s)", plan.target.speed_mps, plan.source.speed_mps);
  out.speed_source += speed;

  scaling.applied = true;
  scaling.plan = plan;
  scaling.summary = sim::GaitScalingSummary(plan);
  out.notes.push_back("walking speed reshaped for sizing: " + scaling.summary);
  return out;
}

}  // namespace forcebot::sizing
