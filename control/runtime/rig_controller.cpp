#include "control/runtime/rig_controller.hpp"

#include <cmath>
#include <limits>

namespace forcebot::runtime {

void ToControllerInput(const RigReadings& r, control::ControllerInput& in) noexcept {
  in.t_s = r.t_s;
  for (Foot f : kFeet) {
    const FootReading& fr = r.foot[Index(f)];
    control::FootMeasurement& m = in.foot[f];
    m.force_x_N = fr.force.fx_N;
    m.force_z_N = fr.force.fz_N;
    m.sensor_t_s = fr.force.valid ? fr.force.stamp_s : -std::numeric_limits<double>::infinity();
    m.sensor_health = fr.force.health;
    m.x_m = fr.x.position_m;
    m.z_m = fr.z.position_m;
    m.vx_mps = fr.x.velocity_mps;
    m.vz_mps = fr.z.velocity_mps;
    m.limit_x_min = fr.x.limit_min;
    m.limit_x_max = fr.x.limit_max;
    m.limit_z_min = fr.z.limit_min;
    m.limit_z_max = fr.z.limit_max;
    m.drive_health[Axis::kX] = fr.x.drive;
    m.drive_health[Axis::kZ] = fr.z.drive;
  }
  in.estop_heartbeat_t_s = r.estop_heartbeat_s;
  in.estop_pressed = r.estop_pressed;
  in.io = r.io;
}

void ToRigCommands(const control::ControllerOutput& out, RigCommands& c) noexcept {
  c.t_s = 0;
  for (Foot f : kFeet) {
    const auto& fo = out.foot[f];
    c.axis[RigAxis{f, Axis::kX}.Ordinal()] = {fo.vx_cmd_mps, true};
    c.axis[RigAxis{f, Axis::kZ}.Ordinal()] = {fo.vz_cmd_mps, true};
  }
}

RigLogRow MakeLogRow(const RigReadings& r, const control::ControllerOutput& out) noexcept {
  RigLogRow row;
  row.t_s = r.t_s;
  for (Foot f : kFeet) {
    const FootReading& fr = r.foot[Index(f)];
    const auto& fo = out.foot[f];
    RigLogFoot& lf = f == Foot::kRight ? row.r : row.l;
    lf.phase = fo.phase == control::Phase::kStance ? 1 : 0;
    lf.fx_N = fr.force.fx_N;
    lf.fz_N = fr.force.fz_N;
    lf.x_m = fr.x.position_m;
    lf.z_m = fr.z.position_m;
    lf.vx_mps = fr.x.velocity_mps;
    lf.vz_mps = fr.z.velocity_mps;
    lf.vx_cmd_mps = fo.vx_cmd_mps;
    lf.vz_cmd_mps = fo.vz_cmd_mps;
  }
  row.walk_speed_mps = out.walk_speed_mps;
  row.travel_x_m = out.travel_x_m;
  row.travel_z_m = out.travel_z_m;
  row.fault = static_cast<int>(out.fault);
  row.stop = static_cast<int>(out.stop_cause);
  return row;
}

RigController::RigController(const control::ControllerParams& params, double t0_s)
    : params_(params), state_(control::MakeState(params, t0_s)),
      next_step_height_m_(std::numeric_limits<double>::quiet_NaN()), base_terrain_(params.terrain) {}

RigController::~RigController() { SetHook(nullptr); }

void RigController::SetHook(CycleHook* hook) noexcept {
  if (hook_) hook_->Attach(nullptr);
  hook_ = hook;
  if (hook_) hook_->Attach(this);
}

// A VR slope s from now on, continuous with the ground where it starts: the slope terrain's origin moves to the
// travel so far, z_g = z_0 + s (x - x_c) at this instant (GroundZ's slope law with x_c' = x_c + t_x, z_0' = z_0 + t_z).
void RigController::ApplySlope(double slope_deg) noexcept {
  params_.terrain = base_terrain_;
  if (slope_deg == 0.0) {
    control::UseFlatTerrain(params_);
    return;
  }
  control::UseSlopeTerrain(params_, slope_deg);
  params_.terrain.x_center_m = base_terrain_.x_center_m - state_.travel.d_x_m;
  params_.terrain.ground_z_m = base_terrain_.ground_z_m - state_.travel.d_z_m;
}

bool RigController::Cycle(double t_s, const RigReadings& readings, RigCommands& commands) noexcept {
  ToControllerInput(readings, in_);
  in_.t_s = t_s;
  in_.activate_request = activate_.exchange(false, std::memory_order_relaxed);
  in_.reset_request = reset_.exchange(false, std::memory_order_relaxed);
  in_.stop_request = static_cast<control::StopCause>(stop_.exchange(0, std::memory_order_relaxed));
  const int jog = jog_axis_.exchange(-1, std::memory_order_acquire);
  in_.jog_request = jog >= 0;
  in_.jog_axis = RigAxisFromOrdinal(static_cast<std::size_t>(jog >= 0 ? jog : 0));
  in_.jog_v_mps = jog_v_mps_.load(std::memory_order_relaxed);
  in_.next_step_height_m = next_step_height_m_.load(std::memory_order_relaxed);
  if (hook_) {
    CycleRequests requests;
    hook_->BeforeStep(t_s, in_, requests);
    if (std::isfinite(requests.slope_deg)) ApplySlope(requests.slope_deg);
  }
  out_ = control::Step(params_, state_, in_);
  if (hook_) hook_->AfterStep(t_s, readings, out_);
  ToRigCommands(out_, commands);
  commands.t_s = t_s;
  return true;
}

}  // namespace forcebot::runtime
