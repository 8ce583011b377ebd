// Test support (not part of the library): a minimal closed loop for the combined controller step at 1 kHz.
// IdealGantries: two ideal-ish gantries (each axis follows its command through a first-order lag tau_s, positions
// integrated) with healthy sensors, E-stop heartbeat at 10 Hz, all stamped with the loop time.
// VirtualUser: a scripted walker that reacts to what the platforms do: it pulls a foot up, swings it forward to a
// target x, pushes it down until the controller reports stance, and otherwise stands on it. Forces are what the
// foot puts on the platform (rig axes, N; standing: f_z < 0). Used by controller_test, the allocation test and
// the benchmark; the real virtual user (Simbody, mocap) lives in design/.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>

#include "control/core/controller.hpp"

namespace forcebot::control::test {

struct IdealGantries {
  ControllerParams p;
  ControllerState s;
  ControllerInput in;
  ControllerOutput out;
  double t = 0.0;
  double tau_s = 0.004;
  PerFoot<double> fx_N{};
  PerFoot<double> fz_N{};

  explicit IdealGantries(const ControllerParams& params) : p(params), s(MakeState(params, 0.0)) {
    for (auto& f : in.foot) f = FootMeasurement{};
    in.foot[Foot::kRight].x_m = -0.15;
    in.foot[Foot::kLeft].x_m = 0.15;
    for (auto& f : in.foot) f.z_m = p.terrain.ground_z_m;
  }
  const FootMeasurement& Measured(Foot f) const { return in.foot[f]; }

  // One control cycle: measurements stamped at t, the step, then the platforms move for one period.
  const ControllerOutput& Tick() {
    t += p.period_s;
    in.t_s = t;
    in.estop_heartbeat_t_s = std::floor(t / 0.1 + 1e-9) * 0.1;
    for (Foot i : kFeet) {
      FootMeasurement& f = in.foot[i];
      f.sensor_t_s = t;
      f.force_x_N = fx_N[i];
      f.force_z_N = fz_N[i];
    }
    out = Step(p, s, in);
    const double a = tau_s > 0.0 ? 1.0 - std::exp(-p.period_s / tau_s) : 1.0;
    for (Foot i : kFeet) {
      FootMeasurement& f = in.foot[i];
      const FootOutput& o = out.foot[i];
      f.vx_mps += a * (o.vx_cmd_mps - f.vx_mps);
      f.vz_mps += a * (o.vz_cmd_mps - f.vz_mps);
      f.x_m += f.vx_mps * p.period_s;
      f.z_m += f.vz_mps * p.period_s;
    }
    in.activate_request = false;
    in.reset_request = false;
    return out;
  }

  void Activate() {
    in.reset_request = true;  // the first steps may have latched "no heartbeat yet"
    Tick();
    Tick();
    in.activate_request = true;
    Tick();
  }
};

struct VirtualUser {
  enum class Leg { kLoaded, kPull, kSwing, kLand };
  PerFoot<Leg> leg{{Leg::kLoaded, Leg::kLoaded}};
  double weight_N = 700.0;
  double push_x_N = 0.0;       // x force of a loaded foot on its platform (< 0 pushes back: speeds a dynamic belt)
  double x_target_m = 0.25;    // swing the foot forward to here
  double lift_m = 0.08;        // swing height above the ground it will land on

  // Sets the rig's forces from the legs' states and what the controller last reported.
  void Apply(IdealGantries& r) {
    int loaded = 0;
    for (Leg l : leg) loaded += l == Leg::kLoaded;
    for (Foot k : kFeet) {
      const FootMeasurement& f = r.Measured(k);
      const FootOutput& o = r.out.foot[k];
      const double h = f.z_m - o.ground_z_m;
      switch (leg[k]) {
        case Leg::kLoaded:
          r.fz_N[k] = -weight_N / std::max(loaded, 1);
          r.fx_N[k] = push_x_N;
          break;
        case Leg::kPull:
          r.fz_N[k] = 45.0;
          r.fx_N[k] = 20.0;
          if (o.phase == Phase::kSwing && h > 0.02) leg[k] = Leg::kSwing;
          break;
        case Leg::kSwing:
          r.fz_N[k] = 8.0 * (h < lift_m ? 1.0 : -1.0) - 30.0 * f.vz_mps;
          r.fx_N[k] = (f.x_m < x_target_m ? 30.0 : 0.0) - 20.0 * std::max(f.vx_mps - 0.8, 0.0) * 10.0;
          if (f.x_m >= x_target_m) leg[k] = Leg::kLand;
          break;
        case Leg::kLand:
          r.fz_N[k] = h > 0.02 ? -15.0 : -150.0;
          r.fx_N[k] = -40.0 * f.vx_mps;
          if (o.phase == Phase::kStance) leg[k] = Leg::kLoaded;
          break;
      }
    }
  }

  // Steps foot i: pull, swing, land. Returns true when the controller reported its heel strike within timeout_s.
  bool TakeStep(IdealGantries& r, Foot i, double timeout_s = 3.0) {
    leg[i] = Leg::kPull;
    const double t_end = r.t + timeout_s;
    while (r.t < t_end) {
      Apply(r);
      r.Tick();
      if (r.out.foot[i].heel_strike) {
        leg[i] = Leg::kLoaded;
        return true;
      }
    }
    return false;
  }

  void Stand(IdealGantries& r, double seconds) {
    const double t_end = r.t + seconds;
    while (r.t < t_end) {
      Apply(r);
      r.Tick();
    }
  }
};

}  // namespace forcebot::control::test
