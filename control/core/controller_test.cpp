// Tests of the combined control step (controller.hpp) in a minimal closed loop (test_gantries.hpp): the profile
// mapping, standing and double stance, a scripted walk with its events, uneven and slope terrain, dynamic speed,
// and the supervisor's last word (E-stop, bad sensor data) seen through the whole step.
#include "control/core/controller.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "control/common/input_error.hpp"
#include "control/core/test_gantries.hpp"

namespace forcebot::control {
namespace {

using test::IdealGantries;
using test::VirtualUser;

profile::RigProfile Profile() {
  profile::RigProfile prof;
  prof.workspace.x_center_m = 0.0;
  prof.workspace.ground_z_m = 0.1;
  prof.x.limits.min_m = -0.5;
  prof.x.limits.max_m = 0.5;
  prof.z.limits.min_m = 0.0;
  prof.z.limits.max_m = 0.5;
  return prof;
}

TEST(Controller, ParamsFromProfileMapsTheProfile) {
  profile::RigProfile prof = Profile();
  prof.control.period_s = 0.002;
  prof.x.admittance.mass_kg = 6.0;
  prof.x.admittance.damping_Ns_per_m = 3.0;
  prof.x.admittance.discretisation = "forward_euler";
  prof.z.admittance.discretisation = "backward_euler";
  prof.z.admittance.transition_mass_kg = 12.0;
  prof.z.admittance.transition_damping_Ns_per_m = 30.0;
  prof.z.admittance.transition_window_s = 0.08;
  prof.x.limits.max_speed_mps = 1.5;  // above the actuator limit: the supervisor takes the lower one
  prof.z.limits.max_speed_mps = 0.6;  // below it: this axis's own cap
  prof.x.limits.soft_margin_m = 0.03;
  prof.z.limits.max_accel_mps2 = 15.0;
  prof.walking.speed_mode = "dynamic";
  prof.walking.max_speed_mps = 0.7;   // above the safety walking limit
  prof.walking.user_mass_kg = 81.0;
  prof.walking.swing_lift_force_N = 25.0;
  prof.walking.stance_load_force_N = 70.0;
  prof.walking.debounce_s = 0.015;
  prof.safety.stop_decel_mps2 = 4.0;
  prof.safety.estop_missed_periods = 3;
  prof.safety.sensor_timeout_s = 0.004;
  const ControllerParams p = ParamsFromProfile(prof);
  EXPECT_EQ(p.period_s, 0.002);
  EXPECT_EQ(p.walking.admittance_x.mass_kg, 6.0);
  EXPECT_EQ(p.walking.admittance_x.damping_Ns_per_m, 3.0);
  EXPECT_EQ(p.walking.admittance_x.discretisation, Discretisation::kForwardEuler);
  EXPECT_EQ(p.walking.admittance_z.discretisation, Discretisation::kBackwardEuler);
  EXPECT_EQ(p.walking.admittance_z.transition_mass_kg, 12.0);
  EXPECT_EQ(p.walking.admittance_z.transition_window_s, 0.08);
  EXPECT_EQ(AxisSpeedLimit(p.supervisor, p.supervisor.axis[Foot::kLeft][Axis::kX]), 1.0);
  EXPECT_EQ(AxisSpeedLimit(p.supervisor, p.supervisor.axis[Foot::kRight][Axis::kZ]), 0.6);
  EXPECT_EQ(p.walking.admittance_z.max_accel_mps2, 15.0);
  EXPECT_EQ(p.walking.command_accel_z_mps2, 15.0);
  EXPECT_DOUBLE_EQ(p.walking.soft_limits.x_min_m, -0.47);
  EXPECT_DOUBLE_EQ(p.walking.soft_limits.x_max_m, 0.47);
  EXPECT_DOUBLE_EQ(p.walking.soft_limits.z_min_m, 0.02);
  EXPECT_DOUBLE_EQ(p.supervisor.axis[Foot::kLeft][Axis::kX].soft_max_m, 0.47);
  EXPECT_DOUBLE_EQ(p.supervisor.axis[Foot::kLeft][Axis::kZ].hard_max_m, 0.5);
  EXPECT_EQ(p.walking.brake_decel_mps2, 4.0);
  EXPECT_EQ(p.supervisor.stop_decel_mps2, 4.0);
  EXPECT_EQ(p.speed.stop.belt_accel_mps2, 4.0);  // a user who stops: the belt within the stop deceleration
  EXPECT_EQ(p.supervisor.estop_missed_periods, 3);
  EXPECT_EQ(p.supervisor.sensor_timeout_s, 0.004);
  EXPECT_EQ(p.speed.mode, SpeedMode::kDynamic);
  EXPECT_EQ(p.speed.max_speed_mps, 0.5);
  EXPECT_EQ(p.speed.user_mass_kg, 81.0);
  EXPECT_EQ(p.gait.swing_lift_force_N, 25.0);
  EXPECT_EQ(p.gait.stance_load_force_N, 70.0);
  EXPECT_EQ(p.gait.debounce_s, 0.015);
  EXPECT_EQ(p.terrain.kind, TerrainKind::kFlat);
  EXPECT_EQ(p.terrain.ground_z_m, 0.1);

  prof.x.admittance.discretisation = "tustin";
  try {
    ParamsFromProfile(prof);
    ADD_FAILURE() << "no error for an unknown discretisation";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("axes.x.admittance.discretisation"), std::string::npos) << e.what();
  }
  prof.x.admittance.discretisation = "zoh";
  prof.walking.speed_mode = "fast";
  EXPECT_THROW(ParamsFromProfile(prof), InputError);
}

TEST(Controller, TerrainSetUpRejectsWhatDoesNotFit) {
  ControllerParams p = ParamsFromProfile(Profile());
  std::vector<double> h(kMaxTerrainSteps + 1, 0.01);
  EXPECT_THROW(UseUnevenTerrain(p, h.data(), static_cast<int>(h.size()), true), InputError);
  h[3] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(UseUnevenTerrain(p, h.data(), 10, true), InputError);
  UseSlopeTerrain(p, 10.0);
  EXPECT_NEAR(p.terrain.slope, std::tan(10.0 * 3.14159265358979323846 / 180.0), 1e-15);
  EXPECT_EQ(p.slope.mode, VerticalCompensation::kEstimated);
}

TEST(Controller, NothingMovesUntilActivated) {
  IdealGantries r(ParamsFromProfile(Profile()));
  VirtualUser u;
  u.Stand(r, 0.5);
  EXPECT_NE(r.out.mode, SupervisorMode::kActive);
  for (const FootOutput& f : r.out.foot) {
    EXPECT_EQ(f.vx_cmd_mps, 0.0);
    EXPECT_EQ(f.vz_cmd_mps, 0.0);
  }
  EXPECT_EQ(r.out.walk_speed_mps, 0.0);
  EXPECT_EQ(r.out.travel_x_m, 0.0);
}

TEST(Controller, AStandingUserIsHeldOnTheGroundAndBothFeetSlideTogether) {
  ControllerParams params = ParamsFromProfile(Profile());  // fixed 0.4 m/s
  params.speed.stop.enabled = false;  // the belt under a user who stands on: the rear-limit brake, not the stop law
  IdealGantries r(params);
  for (auto& f : r.in.foot) f.x_m = 0.3;    // room to slide 0.5 s before the rear soft limit (-0.48)
  VirtualUser u;
  r.Activate();
  ASSERT_EQ(r.out.mode, SupervisorMode::kActive);
  u.Stand(r, 0.5);
  EXPECT_EQ(r.out.support, Support::kDouble);
  EXPECT_EQ(r.out.foot[Foot::kRight].vx_cmd_mps, r.out.foot[Foot::kLeft].vx_cmd_mps);  // double stance: one belt
  EXPECT_DOUBLE_EQ(r.out.foot[Foot::kRight].vx_cmd_mps, -0.4);
  EXPECT_DOUBLE_EQ(r.out.walk_speed_mps, 0.4);
  for (Foot i : kFeet) {
    EXPECT_NEAR(r.Measured(i).z_m, 0.1, 1e-3);
    EXPECT_NEAR(r.out.foot[i].vz_cmd_mps, 0.0, 1e-3);
  }
  // Travel: 0.4 m/s for 0.5 s, reported positive forward.
  EXPECT_NEAR(r.out.travel_x_m, 0.4 * 0.5, 0.005);
  // Standing on, the feet reach the rear of the workspace: the belt brakes to a stop at the soft limit (no fault),
  // both feet together.
  u.Stand(r, 2.0);
  EXPECT_EQ(r.out.foot[Foot::kRight].vx_cmd_mps, r.out.foot[Foot::kLeft].vx_cmd_mps);
  EXPECT_NEAR(r.Measured(Foot::kRight).x_m, r.p.walking.soft_limits.x_min_m, 0.005);
  EXPECT_GE(r.Measured(Foot::kRight).x_m, r.p.walking.soft_limits.x_min_m - 1e-3);  // the 4 ms servo lag
  EXPECT_NEAR(r.out.foot[Foot::kRight].vx_cmd_mps, 0.0, 0.01);
  EXPECT_EQ(r.out.fault, FaultCode::kNone);
}

TEST(Controller, AUserWhoStopsIsBroughtToRestWithinTheStopDecelerationAndHeld) {
  // Fixed 0.4 m/s; the user stands in double stance from activation, with no walking double stance seen yet: the
  // stop threshold is T_min. The belt runs until then, brakes at the profile's stop deceleration, and holds.
  const ControllerParams params = ParamsFromProfile(Profile());
  IdealGantries r(params);
  for (auto& f : r.in.foot) f.x_m = 0.3;
  VirtualUser u;
  r.Activate();
  const double t0 = r.in.t_s;
  const double t_stop = params.speed.stop.min_double_stance_s, a = params.speed.stop.belt_accel_mps2;
  double prev_v = 0.4, max_decel = 0.0, rest_t = -1.0;
  bool stopped_seen = false;
  for (int k = 0; k < 1500; ++k) {
    u.Apply(r);
    r.Tick();
    const double v = r.out.walk_speed_mps;
    max_decel = std::max(max_decel, (prev_v - v) / r.p.period_s);
    prev_v = v;
    if (r.in.t_s - t0 < t_stop - 0.01) {
      ASSERT_DOUBLE_EQ(v, 0.4) << "t " << r.in.t_s - t0;
    }
    stopped_seen = stopped_seen || r.out.user_stopped;
    if (v == 0.0 && rest_t < 0) rest_t = r.in.t_s - t0;
  }
  EXPECT_TRUE(stopped_seen);
  EXPECT_LE(max_decel, a * (1 + 1e-9));
  // At rest after T_min + v / a (the deceleration ramp), to a step.
  EXPECT_NEAR(rest_t, t_stop + 0.4 / a, 3 * r.p.period_s);
  // Held: no belt, the platforms at rest, both where the belt left them: 0.3 - v T_min - v^2 / (2 a).
  EXPECT_EQ(r.out.walk_speed_mps, 0.0);
  EXPECT_EQ(r.out.foot[Foot::kRight].vx_cmd_mps, 0.0);
  EXPECT_NEAR(r.Measured(Foot::kRight).x_m, 0.3 - 0.4 * t_stop - 0.4 * 0.4 / (2 * a), 0.01);
  EXPECT_EQ(r.out.fault, FaultCode::kNone);
  EXPECT_EQ(r.out.mode, SupervisorMode::kActive);
}

TEST(Controller, AScriptedWalkAlternatesPhasesWithTimedEvents) {
  IdealGantries r(ParamsFromProfile(Profile()));
  VirtualUser u;
  r.Activate();
  u.Stand(r, 0.3);
  int strikes = 0, toe_offs = 0;
  double last_toe_off_t = -1.0;
  for (int n = 0; n < 6; ++n) {
    const Foot foot = n % 2 == 0 ? Foot::kRight : Foot::kLeft;
    u.leg[foot] = VirtualUser::Leg::kPull;
    bool struck = false;
    for (int k = 0; k < 3000 && !struck; ++k) {
      u.Apply(r);
      r.Tick();
      const FootOutput& o = r.out.foot[foot];
      if (o.toe_off) {
        ++toe_offs;
        last_toe_off_t = o.event_t_s;
        EXPECT_NEAR(o.event_t_s - o.onset_t_s, r.p.gait.debounce_s, 1e-9);
        EXPECT_EQ(r.out.support, foot == Foot::kRight ? Support::kLeftOnly : Support::kRightOnly);
      }
      if (o.heel_strike) {
        struck = true;
        ++strikes;
        EXPECT_GT(o.event_t_s, last_toe_off_t);
        EXPECT_EQ(r.out.support, Support::kDouble);
        EXPECT_NEAR(r.Measured(foot).z_m, 0.1, r.p.gait.ground_contact_tolerance_m);
      }
      // Never the two platforms apart in double stance, once the heel-strike slew (<= 1.4 m/s at 20 m/s^2,
      // 70 ms) is over.
      if (r.out.support == Support::kDouble && r.out.foot[Foot::kRight].time_in_phase_s > 0.075 &&
          r.out.foot[Foot::kLeft].time_in_phase_s > 0.075) {
        ASSERT_EQ(r.out.foot[Foot::kRight].vx_cmd_mps, r.out.foot[Foot::kLeft].vx_cmd_mps);
      }
    }
    ASSERT_TRUE(struck) << "step " << n;
    u.leg[foot] = VirtualUser::Leg::kLoaded;
    u.Stand(r, 0.15);
  }
  EXPECT_EQ(strikes, 6);
  EXPECT_EQ(toe_offs, 6);
  EXPECT_EQ(r.out.step_index, 6);
  EXPECT_EQ(r.out.fault, FaultCode::kNone) << FaultName(FirstFault(r.out.latched_mask));
  EXPECT_GT(r.out.travel_x_m, 1.0);
}

TEST(Controller, UnevenTerrainReachesEachStepsHeight) {
  ControllerParams p = ParamsFromProfile(Profile());
  const double heights[] = {0.04, -0.03, 0.06, 0.0, 0.02, -0.02};
  UseUnevenTerrain(p, heights, 6, false);
  IdealGantries r(p);
  VirtualUser u;
  u.lift_m = 0.10;
  r.Activate();
  u.Stand(r, 0.2);
  for (int n = 0; n < 6; ++n) {
    const Foot foot = n % 2 == 0 ? Foot::kRight : Foot::kLeft;
    ASSERT_TRUE(u.TakeStep(r, foot)) << "step " << n;
    EXPECT_NEAR(r.out.foot[foot].ground_z_m, 0.1 + heights[n], 1e-12);
    u.Stand(r, 0.3);
    // Commanded height reached within 5 mm while the foot is in stance.
    EXPECT_NEAR(r.Measured(foot).z_m, 0.1 + heights[n], 0.005) << "step " << n;
    EXPECT_EQ(r.out.foot[foot].phase, Phase::kStance);
  }
  EXPECT_EQ(r.out.fault, FaultCode::kNone) << FaultName(FirstFault(r.out.latched_mask));
  EXPECT_EQ(r.out.slope, 0.0);  // the paper's uneven case: no vertical compensation
}

TEST(Controller, AStepHeightFromVrOverridesTheTerrain) {
  IdealGantries r(ParamsFromProfile(Profile()));
  VirtualUser u;
  u.lift_m = 0.1;
  r.Activate();
  u.Stand(r, 0.2);
  r.in.next_step_height_m = 0.05;  // the VR says: the next step lands 5 cm up
  ASSERT_TRUE(u.TakeStep(r, Foot::kRight));
  EXPECT_NEAR(r.out.foot[Foot::kRight].ground_z_m, 0.15, 1e-12);
  r.in.next_step_height_m = std::numeric_limits<double>::quiet_NaN();  // back to the (flat) terrain
  u.Stand(r, 0.3);
  EXPECT_NEAR(r.Measured(Foot::kRight).z_m, 0.15, 0.005);
  ASSERT_TRUE(u.TakeStep(r, Foot::kLeft));
  EXPECT_NEAR(r.out.foot[Foot::kLeft].ground_z_m, 0.1, 1e-12);
}

TEST(Controller, SlopeTerrainEstimatesTheSlopeAndClimbs) {
  ControllerParams p = ParamsFromProfile(Profile());
  UseSlopeTerrain(p, 6.0);
  const double m = std::tan(6.0 * 3.14159265358979323846 / 180.0);
  IdealGantries r(p);
  VirtualUser u;
  r.Activate();
  u.Stand(r, 0.2);
  std::vector<double> estimates;
  for (int n = 0; n < 10; ++n) {
    const Foot foot = n % 2 == 0 ? Foot::kRight : Foot::kLeft;
    ASSERT_TRUE(u.TakeStep(r, foot)) << "step " << n;
    estimates.push_back(r.out.slope);
    u.Stand(r, 0.1);
  }
  for (double e : estimates) std::printf("slope estimate %.5f (terrain %.5f)\n", e, m);
  // The estimate converges to the terrain's slope (the first steps start from flat).
  EXPECT_NEAR(estimates.back(), m, 0.02 * m);
  // Stance platforms slide along it: v_z = m v_x.
  EXPECT_NEAR(r.out.foot[Foot::kRight].vz_cmd_mps, r.out.slope * r.out.foot[Foot::kRight].vx_cmd_mps, 0.01);
  // Travel: up as much as the slope says, within 10 %, measured over the second half of the walk.
  const double x0 = r.out.travel_x_m, z0 = r.out.travel_z_m;
  for (int n = 0; n < 6; ++n) {
    ASSERT_TRUE(u.TakeStep(r, n % 2 == 0 ? Foot::kRight : Foot::kLeft));
    u.Stand(r, 0.1);
  }
  const double dx = r.out.travel_x_m - x0, dz = r.out.travel_z_m - z0;
  EXPECT_GT(dx, 1.0);
  std::printf("travel over the last 6 steps: dx %.3f m, dz %.4f m, dz/dx %.5f\n", dx, dz, dz / dx);
  EXPECT_NEAR(dz / dx, m, 0.1 * m);
  EXPECT_EQ(r.out.fault, FaultCode::kNone) << FaultName(FirstFault(r.out.latched_mask));
}

TEST(Controller, DynamicSpeedFollowsThePushAndStopsWhenTheUserStands) {
  profile::RigProfile prof = Profile();
  prof.walking.speed_mode = "dynamic";
  prof.walking.user_mass_kg = 70.0;
  IdealGantries r(ParamsFromProfile(prof));
  VirtualUser u;
  r.Activate();
  u.Stand(r, 0.3);
  EXPECT_EQ(r.out.walk_speed_mps, 0.0);
  // Walk while pushing each stance platform back with 20 N: the belt speeds up (to the 0.5 m/s clamp).
  u.push_x_N = -20.0;
  double peak = 0.0;
  for (int n = 0; n < 6; ++n) {
    ASSERT_TRUE(u.TakeStep(r, n % 2 == 0 ? Foot::kRight : Foot::kLeft));
    peak = std::max(peak, r.out.walk_speed_mps);
  }
  EXPECT_GT(peak, 0.3);
  EXPECT_LE(peak, 0.5);
  // Stop pushing and stand in double stance: the estimate comes down and the feet stop sliding.
  u.push_x_N = 0.0;
  u.Stand(r, 4.0);
  EXPECT_LT(r.out.walk_speed_mps, 0.01);
  EXPECT_TRUE(r.out.standing);
  EXPECT_NEAR(r.out.foot[Foot::kRight].vx_cmd_mps, 0.0, 0.01);
  EXPECT_EQ(r.out.fault, FaultCode::kNone) << FaultName(FirstFault(r.out.latched_mask));
}

TEST(Controller, EstopStopsAndHoldsTheUserAndTravelStops) {
  IdealGantries r(ParamsFromProfile(Profile()));
  VirtualUser u;
  r.Activate();
  u.Stand(r, 0.2);
  // Mid-swing of the right foot.
  u.leg[Foot::kRight] = VirtualUser::Leg::kPull;
  for (int k = 0; k < 250; ++k) {
    u.Apply(r);
    r.Tick();
  }
  ASSERT_EQ(r.out.foot[Foot::kRight].phase, Phase::kSwing);
  const double z_before = r.Measured(Foot::kRight).z_m;
  const double travel_before = r.out.travel_x_m;
  r.in.estop_pressed = true;
  u.Apply(r);
  r.Tick();
  r.in.estop_pressed = false;
  EXPECT_EQ(r.out.fault, FaultCode::kEstopPressed);
  EXPECT_EQ(r.out.mode, SupervisorMode::kStopping);
  EXPECT_EQ(r.out.walk_speed_mps, 0.0);
  for (int k = 0; k < 1000; ++k) {
    u.Apply(r);
    r.Tick();
  }
  EXPECT_EQ(r.out.mode, SupervisorMode::kHeld);
  for (const FootOutput& f : r.out.foot) {
    EXPECT_EQ(f.vx_cmd_mps, 0.0);
    EXPECT_EQ(f.vz_cmd_mps, 0.0);
  }
  // The swing foot was held in the air (it stopped within the ramp's braking distance, it did not drop).
  EXPECT_GT(r.Measured(Foot::kRight).z_m, z_before - 0.01);
  EXPECT_NEAR(r.out.travel_x_m, travel_before, 0.4 * 0.002 + 1e-9);
  EXPECT_EQ(r.out.fault, FaultCode::kEstopPressed);
  // Reset (the cause is gone) and activate: walking resumes.
  r.in.reset_request = true;
  u.Apply(r);
  r.Tick();
  EXPECT_EQ(r.out.mode, SupervisorMode::kInactive);
  r.in.activate_request = true;
  u.Apply(r);
  r.Tick();
  EXPECT_EQ(r.out.mode, SupervisorMode::kActive);
}

TEST(Controller, BadSensorDataFaultsWithoutPoisoningTheCommands) {
  IdealGantries r(ParamsFromProfile(Profile()));
  VirtualUser u;
  r.Activate();
  u.Stand(r, 0.2);
  r.fz_N[Foot::kLeft] = std::numeric_limits<double>::quiet_NaN();
  r.Tick();
  EXPECT_EQ(r.out.fault, FaultCode::kSensorInvalid);
  for (int k = 0; k < 200; ++k) {
    r.fz_N[Foot::kLeft] = std::numeric_limits<double>::quiet_NaN();
    r.Tick();
    for (const FootOutput& f : r.out.foot) {
      ASSERT_TRUE(std::isfinite(f.vx_cmd_mps));
      ASSERT_TRUE(std::isfinite(f.vz_cmd_mps));
    }
  }
  EXPECT_EQ(r.out.mode, SupervisorMode::kHeld);
  // A stale sensor: its time stamp 6 ms old (timeout 5 ms). Stepped directly, since Tick restamps the sensors.
  IdealGantries q(ParamsFromProfile(Profile()));
  q.Activate();
  u.Stand(q, 0.1);
  ASSERT_EQ(q.out.mode, SupervisorMode::kActive);
  ControllerInput in = q.in;
  in.t_s = q.t + q.p.period_s;
  in.foot[Foot::kLeft].sensor_t_s = in.t_s;
  in.foot[Foot::kRight].sensor_t_s = in.t_s - 0.006;
  const ControllerOutput o = Step(q.p, q.s, in);
  EXPECT_EQ(o.fault, FaultCode::kSensorStale);
}

}  // namespace
}  // namespace forcebot::control
