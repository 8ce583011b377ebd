// A trial reshaped to another walking speed (see speed_scaling.hpp).
#include "design/size_run/speed_scaling.hpp"

#include <algorithm>
#include <cstdio>

#include "control/common/input_error.hpp"
#include "design/sim/gait_scaling.hpp"
#include "design/sim/user_motion.hpp"

namespace forcebot::sizing {

namespace {

sim::PointKinematics Kinematics(const mocap::PointTrack& p) {
  return {p.x_m, p.z_m, p.vx_mps, p.vz_mps, p.ax_mps2, p.az_mps2};
}

void Assign(mocap::PointTrack& p, sim::PointKinematics&& k) {
  p.x_m = std::move(k.x_m);
  p.z_m = std::move(k.z_m);
  p.vx_mps = std::move(k.vx_mps);
  p.vz_mps = std::move(k.vz_mps);
  p.ax_mps2 = std::move(k.ax_mps2);
  p.az_mps2 = std::move(k.az_mps2);
}

void AssignFoot(mocap::FootTrack& track, const sim::FootMotion& m) {
  track.t_s = m.t_s;
  track.x_m = m.x_m;
  track.z_m = m.z_m;
  track.vx_mps = m.vx_mps;
  track.vz_mps = m.vz_mps;
  track.ax_mps2 = m.ax_mps2;
  track.az_mps2 = m.az_mps2;
  track.grf_x_N = m.grf_x_N;
  track.grf_z_N = m.grf_z_N;
  track.grf_valid = m.grf_valid;
  track.stance = m.stance;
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
  const sim::UserMotion scaled = sim::ScaleGait(motion, plan);
  const double x_c = sim::ScalingCentre(motion);

  mocap::Trial out = trial;
  AssignFoot(out.right, scaled.foot[0]);
  AssignFoot(out.left, scaled.foot[1]);
  for (mocap::FootTrack* f : {&out.right, &out.left}) {
    Assign(f->heel, sim::ReshapePoint(Kinematics(f->heel), plan, x_c));
    Assign(f->toe, sim::ReshapePoint(Kinematics(f->toe), plan, x_c));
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
  scaling.source_speed_mps = plan.source.speed_mps;
  scaling.target_speed_mps = plan.target.speed_mps;
  scaling.source_stride_m = plan.source.stride_m;
  scaling.target_stride_m = plan.target.stride_m;
  scaling.source_cycle_s = plan.source.cycle_s;
  scaling.target_cycle_s = plan.target.cycle_s;
  scaling.time_rate = plan.time_rate;
  scaling.length_scale = plan.length_scale;
  scaling.summary = sim::GaitScalingSummary(plan);
  out.notes.push_back("walking speed reshaped for sizing: " + scaling.summary);
  return out;
}

}  // namespace forcebot::sizing
