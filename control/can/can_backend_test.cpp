// Tests of the CAN backend through the runtime's hardware seam (RigBackend) with the real controller in the loop
// (runtime::RigController on control::ParamsFromProfile of the shipped profile data/rig/forcebot.yaml, whose
// `bus:` section is the default layout), against simulated drives, sensors and E-stop on memory buses:
// full start-up, 10 s of 1 kHz cycles with a standing user, every fault path ending in the supervisor's safe
// stop (stopping, then held, velocities ramped to 0, Z held, nothing disabled) with the reason named, dry run,
// bad layouts, the unit / axis mappings, the unload-gated shutdown, and no allocation in Read/Write.
#include "control/can/can_backend.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <new>

#include "control/can/bus_plan.hpp"
#include "control/can/can_json.hpp"
#include "control/can/can_session.hpp"
#include "control/can/sim_can_devices.hpp"
#include "control/common/input_error.hpp"
#include "control/core/controller.hpp"
#include "control/profile/profile_io.hpp"
#include "control/runtime/rig_controller.hpp"

// ---- allocation counting (malloc-backed global operator new; paused around the simulated side) ----
namespace {
std::atomic<long> g_allocs{0};
thread_local bool g_counting = false;
struct PauseCounting {
  bool was = g_counting;
  PauseCounting() { g_counting = false; }
  ~PauseCounting() { g_counting = was; }
};
void* CountedAlloc(std::size_t n) {
  if (g_counting) g_allocs.fetch_add(1, std::memory_order_relaxed);
  void* p = std::malloc(n ? n : 1);
  if (!p) throw std::bad_alloc();
  return p;
}
}  // namespace
void* operator new(std::size_t n) { return CountedAlloc(n); }
void* operator new[](std::size_t n) { return CountedAlloc(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace forcebot::can {
namespace {

using cia402::DriveState;
using control::FaultCode;
using control::SupervisorMode;

const std::string kProfile = std::string(FORCEBOT_SOURCE_DIR) + "/data/rig/forcebot.yaml";
constexpr double kG = 9.80665;

const profile::RigProfile& Profile() {
  static const profile::RigProfile p = profile::LoadProfileOrThrow(kProfile);
  return p;
}

bool Disabled(DriveState s) {
  return s == DriveState::kSwitchOnDisabled || s == DriveState::kReadyToSwitchOn || s == DriveState::kSwitchedOn ||
         s == DriveState::kNotReadyToSwitchOn;
}

// The 0.5 LSB bound of the host's wrench, per sensor axis (as in rig_io_test.cpp).
double QuantBound(const ati::Calibration& c, int i) {
  double s = 0;
  for (int j = 0; j < 6; ++j) s += std::fabs(double(c.matrix[i][j]));
  const double u = i < 3 ? ati::ForceUnitToN(c.force_unit) : ati::TorqueUnitToNm(c.torque_unit);
  return 0.5 * u / (i < 3 ? c.counts_per_force : c.counts_per_torque) * s + 1e-9;
}

// The shipped profile's layout on simulated devices, the backend, and the controller.
struct World {
  explicit World(bool dry_run = false, BusLayout layout_in = LoadBusLayout(kProfile))
      : layout(std::move(layout_in)), sim(layout), clock(sim) {
    // The platforms start where the rig is parked: X mid-travel, Z on the virtual ground.
    const double ground = Profile().workspace.ground_z_m;
    for (Foot f : {Foot::kRight, Foot::kLeft}) {
      const DriveLayout& dz = FindDrive(f, Axis::kZ);
      sim.Drive(f, Axis::kZ).SetPositionCounts(
          (ground - dz.position_offset_m) / dz.direction / MetresPerCount(Profile().z.drivetrain));
    }
    options = BackendOptionsFromProfile(Profile(), dry_run);
    options.unload_timeout_s = 1.0;
    clock.before_step = [this](double t) { BeforeStep(t); };
  }
  static double MetresPerCount(const profile::Drivetrain& d) {
    return d.travel_per_rev_m / (d.gear_ratio * d.encoder_counts_per_rev);  // independent of DriveUnits
  }
  const DriveLayout& FindDrive(Foot f, Axis a) const {
    for (const auto& b : layout.buses) {
      for (const auto& d : b.drives) {
        if (d.foot == f && d.axis == a) return d;
      }
    }
    throw std::out_of_range("no drive");
  }
  const AtiLayout& FindAti(Foot f) const {
    for (const auto& b : layout.buses) {
      for (const auto& a : b.ati) {
        if (a.foot == f) return a;
      }
    }
    throw std::out_of_range("no sensor");
  }
  void Build() {
    backend = std::make_unique<CanRigBackend>(layout, sim.Buses(), &clock, options);
    controller = std::make_unique<runtime::RigController>(control::ParamsFromProfile(Profile()), 0.0);
  }
  bool Start() {
    if (!backend) Build();
    return backend->Start(error);
  }
  // The load of a user standing still on both platforms (rig axes), into the sensors (their axes).
  void SetRigWrench(Foot f, const double w_rig[6]) {
    double s[6];
    FindAti(f).RigToSensor(w_rig, s);
    sim.Ati(f).SetWrench(ati::Wrench{s[0], s[1], s[2], s[3], s[4], s[5]});
  }
  void BeforeStep(double t) {
    if (inject && !injected && t >= inject_at_s) {
      injected = true;
      inject();
    }
    for (Foot f : {Foot::kRight, Foot::kLeft}) {
      double w[6] = {0, 0, standing ? -0.5 * user_kg * kG : 0.0, 0, 0, 0};
      if (drive_wrench) SetRigWrench(f, w);
    }
    for (auto* d : sim.Drives()) {
      ever_enabled = ever_enabled || d->State() == DriveState::kOperationEnabled;
      if (ever_enabled && Disabled(d->State()) && !allow_disable) disabled_while_running = true;
    }
  }
  cia402::SimDrive& d(Foot f, Axis a) { return sim.Drive(f, a); }

  BusLayout layout;
  SimCanDevices sim;
  SimCanClock clock;
  CanBackendOptions options;
  std::unique_ptr<CanRigBackend> backend;
  std::unique_ptr<runtime::RigController> controller;
  std::string error;
  bool standing = false;
  bool drive_wrench = true;            // BeforeStep sets the sensors' wrenches (standing or unloaded)
  double user_kg = 90.0;
  std::function<void()> inject;
  double inject_at_s = 1e9;
  bool injected = false;
  bool ever_enabled = false;
  bool allow_disable = false;          // set before Stop(): from then on disabling is the point
  bool disabled_while_running = false;
};

// What a session looked like, cycle by cycle.
struct Trace {
  double fault_t_s = -1, stopping_t_s = -1, held_t_s = -1;
  FaultCode fault = FaultCode::kNone;
  control::StopCause stop_cause = control::StopCause::kNone;
  std::string cause_name;              // the supervisor's named cause of the stop's fault
  bool mode_order_ok = true;           // inactive/active -> stopping -> held, never back
  double worst_ramp_excess_mps = 0;    // |v(k)| - |v(k-1)| beyond a dt once stopping (must be <= 0)
  double max_cmd_after_held_mps = 0;
  double z_at_fault[2] = {0, 0}, max_z_drift_held_m = 0;
  double max_fz_err_N = 0;             // standing: |fz - (-m g / 2)|
  double min_x_m = 1e9, max_x_m = -1e9, min_z_m = 1e9, max_z_m = -1e9;
  double x_cmd_integral[2] = {0, 0}, x0[2] = {0, 0};
  bool have_x0 = false;
  long cycles = 0;
};

CycleObserver Observe(World& w, Trace& tr, double decel_mps2, double dt_s) {
  auto prev = std::make_shared<std::array<double, 4>>();
  auto prev_mode = std::make_shared<SupervisorMode>(SupervisorMode::kInactive);
  return [&w, &tr, prev, prev_mode, decel_mps2, dt_s](double t, const runtime::RigReadings& r,
                                                      const runtime::RigCommands& c,
                                                      const control::ControllerOutput& out) {
    ++tr.cycles;
    const SupervisorMode m = out.mode;
    if (int(m) < int(*prev_mode) && !(*prev_mode == SupervisorMode::kInactive)) tr.mode_order_ok = false;
    if (out.stop_cause != control::StopCause::kNone && tr.fault_t_s < 0) {  // a fault's, or a request's, stop
      tr.fault_t_s = t;
      tr.fault = out.fault;
      tr.stop_cause = out.stop_cause;
      tr.cause_name = out.cause_name;
      tr.z_at_fault[0] = r.foot[0].z.position_m;
      tr.z_at_fault[1] = r.foot[1].z.position_m;
    }
    // The latched cause as the stop goes on (a drive's EMCY code may name it a frame after its Fault state).
    if (tr.fault_t_s >= 0 && out.fault != FaultCode::kNone) tr.cause_name = out.cause_name;
    if (m == SupervisorMode::kStopping && tr.stopping_t_s < 0) tr.stopping_t_s = t;
    if (m == SupervisorMode::kHeld && tr.held_t_s < 0) tr.held_t_s = t;
    for (int i = 0; i < 4; ++i) {
      const double v = c.axis[i].velocity_mps;
      if (m == SupervisorMode::kStopping || m == SupervisorMode::kHeld) {
        tr.worst_ramp_excess_mps = std::fmax(tr.worst_ramp_excess_mps, std::fabs(v) - std::fabs((*prev)[size_t(i)]) );
        EXPECT_LE(std::fabs(v), std::fabs((*prev)[size_t(i)]) + 1e-12) << "axis " << i << " at " << t;
        EXPECT_LE(std::fabs((*prev)[size_t(i)]) - std::fabs(v), decel_mps2 * dt_s + 1e-9) << "axis " << i << " at " << t;
        EXPECT_TRUE(c.axis[i].enable) << "the safe stop keeps every drive enabled";
      }
      if (m == SupervisorMode::kHeld) tr.max_cmd_after_held_mps = std::fmax(tr.max_cmd_after_held_mps, std::fabs(v));
      (*prev)[size_t(i)] = v;
    }
    if (m == SupervisorMode::kHeld && tr.fault_t_s >= 0) {
      for (int f = 0; f < 2; ++f) {
        tr.max_z_drift_held_m = std::fmax(tr.max_z_drift_held_m, std::fabs(r.foot[f].z.position_m - tr.z_at_fault[f]));
      }
    }
    if (!tr.have_x0) {
      tr.have_x0 = true;
      tr.x0[0] = r.foot[0].x.position_m;
      tr.x0[1] = r.foot[1].x.position_m;
    }
    for (int f = 0; f < 2; ++f) {
      tr.x_cmd_integral[f] += c.axis[2 * f].velocity_mps * dt_s;
      tr.min_x_m = std::fmin(tr.min_x_m, r.foot[f].x.position_m);
      tr.max_x_m = std::fmax(tr.max_x_m, r.foot[f].x.position_m);
      tr.min_z_m = std::fmin(tr.min_z_m, r.foot[f].z.position_m);
      tr.max_z_m = std::fmax(tr.max_z_m, r.foot[f].z.position_m);
      // (the first readings of the session still answer polls sent before the user stood)
      if (w.standing && t >= 0.005 && out.fault == FaultCode::kNone && r.foot[f].force.valid) {
        tr.max_fz_err_N = std::fmax(tr.max_fz_err_N, std::fabs(r.foot[f].force.fz_N + 0.5 * w.user_kg * kG));
      }
    }
    *prev_mode = m;
  };
}

CanSessionOptions Session(double duration_s) {
  CanSessionOptions o;
  o.period_s = Profile().control.period_s;
  o.duration_s = duration_s;
  o.realtime = false;
  o.held_end_s = 0.2;
  return o;
}

// ---------------------------------------------------------------------------------------------------------------

TEST(CanBackend, ShippedProfileLayoutIsTheDefaultLayoutAndFits) {
  const BusLayout a = LoadBusLayout(kProfile);
  const BusLayout b = LoadBusLayout(std::string(FORCEBOT_SOURCE_DIR) + "/control/can/default_bus.yaml");
  EXPECT_EQ(PlanToJson(PlanBuses(a)).dump(), PlanToJson(PlanBuses(b)).dump());
  const PlanCheck c = CheckPlan(a);
  EXPECT_TRUE(c.ok);
  for (const auto& bus : PlanBuses(a).buses) EXPECT_NEAR(bus.load, 0.700, 0.0005) << bus.name;
  const auto load = profile::LoadProfile(kProfile);
  EXPECT_TRUE(load.ok()) << profile::FormatProblems(load.problems, kProfile);
  EXPECT_FALSE(load.profile.bus_yaml.empty());
  // A profile written back (sizing's profile.yaml) keeps a layout that plans the same.
  const BusLayout written = ParseBusLayoutText(profile::ToYaml(load.profile), "written.yaml");
  EXPECT_EQ(PlanToJson(PlanBuses(written)).dump(), PlanToJson(PlanBuses(a)).dump());
  EXPECT_EQ(written.buses[1].ati[0].rig_from[0], 0);
  EXPECT_EQ(written.buses[0].drives[1].direction, 1);
}

TEST(CanBackend, FullStartupReportsEveryNodeTaresAndEnables) {
  World w;
  ASSERT_TRUE(w.Start()) << w.error;
  EXPECT_EQ(w.backend->Io().Phase(), RigIoPhase::kRunning);
  for (auto* d : w.sim.Drives()) {
    EXPECT_EQ(d->State(), DriveState::kOperationEnabled);
    EXPECT_EQ(d->Mode(), cia402::kModeCyclicSyncVelocity);
  }
  const CanReport rep = w.backend->Report();
  ASSERT_EQ(rep.nodes.size(), 6u);
  std::string nodes;
  for (const std::string& n : rep.nodes) nodes += n + "\n";
  for (const char* s : {"right_x node 1: serial 1001", "right_z node 2: serial 1002", "left_x node 3: serial 1003",
                        "left_z node 4: serial 1004", "serial 'FT-R-001'", "serial 'FT-L-002'"}) {
    EXPECT_NE(nodes.find(s), std::string::npos) << s << " in " << nodes;
  }
  ASSERT_EQ(rep.tare.size(), 2u);
  for (const TareReport& t : rep.tare) {
    const double F = std::hypot(t.untared.fx_N, t.untared.fy_N, t.untared.fz_N);
    EXPECT_GT(F, 1.0);    // the simulated gauges have a zero offset: the tare removed something
    EXPECT_LT(F, 250.0);  // and it was not a user
  }
  ASSERT_TRUE(rep.phase.has_value());
  EXPECT_EQ(*rep.phase, RigIoPhase::kRunning);
  EXPECT_FALSE(rep.dry_run);
  // The JSON view at the edge carries the same figures under the documented keys.
  const nlohmann::json j = ToJson(rep);
  EXPECT_EQ(j["phase"], "running");
  EXPECT_EQ(j["dry_run"], false);
  ASSERT_EQ(j["nodes"].size(), 6u);
  ASSERT_EQ(j["tare"].size(), 2u);
  EXPECT_EQ(j["tare"][0]["untared_force_N"][2].get<double>(), rep.tare[0].untared.fz_N);
  ASSERT_EQ(j["startup_steps"].size(), rep.startup_steps.size());
  EXPECT_EQ(j["startup_steps"].back()["step"], "running");
  EXPECT_EQ(j["buses"].size(), 2u);
  EXPECT_GT(w.backend->StartupSeconds(), 0.0);
  EXPECT_LT(w.backend->StartupSeconds(), 1.0);
  // The first reading after the start-up: tared, fresh, E-stop fresh, no fault, positions where parked.
  runtime::RigReadings r;
  w.backend->Read(0.0, r);
  for (int f = 0; f < 2; ++f) {
    EXPECT_TRUE(r.foot[f].force.valid);
    EXPECT_NEAR(r.foot[f].force.fz_N, 0.0, 0.5);
    EXPECT_LE(0.0 - r.foot[f].force.stamp_s, Profile().safety.sensor_timeout_s);
    EXPECT_NEAR(r.foot[f].z.position_m, Profile().workspace.ground_z_m, 1e-6);
    EXPECT_NEAR(r.foot[f].x.position_m, 0.0, 1e-9);
    EXPECT_TRUE(r.foot[f].x.enabled && r.foot[f].z.enabled);
  }
  EXPECT_LE(0.0 - r.estop_heartbeat_s, 0.2);
  EXPECT_EQ(r.io.level, HealthLevel::kOk);
  std::printf("start-up: %.3f s of bus time\n%s", w.backend->StartupSeconds(), w.backend->ReportText().c_str());
}

TEST(CanBackend, TenSecondsStandingUserWithTheControllerInTheLoop) {
  World w;
  ASSERT_TRUE(w.Start()) << w.error;
  w.standing = true;  // the user steps on after the tare
  Trace tr;
  const double dt = Profile().control.period_s;
  const auto wall0 = std::chrono::steady_clock::now();
  const CanSessionResult res = RunCanSession(*w.backend, *w.controller, Session(10.0), nullptr, nullptr,
                                             Observe(w, tr, Profile().safety.stop_decel_mps2, dt));
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  EXPECT_TRUE(res.ever_active);
  // No fault for the 10 s: the only stop is the end-of-run request, named as such.
  EXPECT_GE(tr.fault_t_s, 10.0 - 1e-9) << control::FaultName(tr.fault) << "\n" << w.backend->FaultReport();
  EXPECT_EQ(res.stop_cause, control::StopCause::kEndOfRun);
  EXPECT_EQ(res.fault, FaultCode::kNone);
  EXPECT_STREQ(w.backend->Reason(), "");
  EXPECT_EQ(res.mode, SupervisorMode::kHeld);
  EXPECT_TRUE(tr.mode_order_ok);
  EXPECT_EQ(tr.max_cmd_after_held_mps, 0.0);
  EXPECT_GE(tr.cycles, 10000);
  // The standing user's weight share, in rig axes, within the quantisation of the Fz channel.
  const ati::Calibration& cal = w.sim.Ati(Foot::kRight).Config().cal;
  EXPECT_LE(tr.max_fz_err_N, QuantBound(cal, 2) + 1e-6);
  // Stance: the belt slid both platforms back at the walking speed until the user-stop law saw a double stance
  // past its threshold (a user who stands has stopped: speed_estimator.hpp) and braked it to rest at its limit.
  const auto& lim = Profile().x.limits;
  const control::SpeedEstimatorParams& sp = w.controller->params().speed;
  const double v = sp.fixed_speed_mps;
  EXPECT_NEAR(tr.max_x_m - tr.min_x_m, v * sp.stop.min_double_stance_s + v * v / (2 * sp.stop.belt_accel_mps2), 0.01);
  EXPECT_GE(tr.min_x_m, lim.min_m + lim.soft_margin_m - 0.005);
  EXPECT_LE(tr.max_x_m, lim.max_m - lim.soft_margin_m);
  // Z stayed on the ground under the load.
  EXPECT_NEAR(tr.min_z_m, Profile().workspace.ground_z_m, 0.002);
  EXPECT_NEAR(tr.max_z_m, Profile().workspace.ground_z_m, 0.002);
  // The commands reached the drives in metres: position moved by the command's integral (within the lag),
  // checked against the drives' own encoder counts converted with the profile's numbers.
  for (Foot f : {Foot::kRight, Foot::kLeft}) {
    const double x_m = w.d(f, Axis::kX).PositionCounts() * World::MetresPerCount(Profile().x.drivetrain);
    EXPECT_NEAR(x_m - tr.x0[int(f)], tr.x_cmd_integral[int(f)], 0.004) << FootName(f);
    EXPECT_EQ(w.d(f, Axis::kX).State(), DriveState::kOperationEnabled);
    EXPECT_EQ(w.d(f, Axis::kZ).State(), DriveState::kOperationEnabled);
  }
  EXPECT_FALSE(w.disabled_while_running);
  EXPECT_EQ(w.backend->Io().Faults().StopCount(), 0) << w.backend->FaultReport();
  std::printf("10 s at 1 kHz with the controller: %.2f s wall, x from %.3f to %.3f m, |fz err| %.3f N, "
              "step median %.1f us, max %.1f us\n",
              wall_s, tr.min_x_m, tr.max_x_m, tr.max_fz_err_N, res.loop.step_median_us, res.loop.step_max_us);

  // The user is still on the platforms: the shutdown holds and never disables.
  w.backend->Stop();
  EXPECT_EQ(w.backend->Outcome(), StopOutcome::kLeftHolding);
  EXPECT_FALSE(w.disabled_while_running);
  for (auto* d : w.sim.Drives()) EXPECT_EQ(d->State(), DriveState::kOperationEnabled);
  // With the host gone the drives' heartbeat consumers fire: quick stop, holding (still not disabled).
  for (int k = 0; k < 500; ++k) w.sim.SetTime(w.clock.Now() + 0.001 * (k + 1));
  for (auto* d : w.sim.Drives()) {
    EXPECT_EQ(d->State(), DriveState::kQuickStopActive);
    EXPECT_NEAR(d->VelocityCountsPerS(), 0.0, 1.0);
  }
}

TEST(CanBackend, UserStepsOffThenTheShutdownDisablesInOrder) {
  World w;
  ASSERT_TRUE(w.Start()) << w.error;
  w.standing = true;
  w.inject_at_s = w.clock.Now() + 1.5;
  w.inject = [&] { w.standing = false; };
  const CanSessionResult res = RunCanSession(*w.backend, *w.controller, Session(2.0));
  EXPECT_EQ(res.mode, SupervisorMode::kHeld);
  w.allow_disable = true;
  w.backend->Stop();
  EXPECT_EQ(w.backend->Outcome(), StopOutcome::kDisabled) << w.backend->ReportText();
  for (auto* d : w.sim.Drives()) {
    EXPECT_EQ(d->State(), DriveState::kSwitchOnDisabled);
    EXPECT_NEAR(d->VelocityCountsPerS(), 0.0, 1.0);
  }
  EXPECT_EQ(w.backend->Report().stop_outcome, StopOutcome::kDisabled);
  EXPECT_EQ(ToJson(w.backend->Report())["stop_outcome"], "disabled");
}

TEST(CanBackend, SignalStopIsTheSupervisorsSafeStop) {
  World w;
  ASSERT_TRUE(w.Start()) << w.error;
  w.standing = true;
  std::atomic<bool> sig{false};
  w.inject_at_s = w.clock.Now() + 2.0;
  w.inject = [&] { sig.store(true); };
  Trace tr;
  const CanSessionResult res = RunCanSession(*w.backend, *w.controller, Session(60.0), &sig, nullptr,
                                             Observe(w, tr, Profile().safety.stop_decel_mps2, 0.001));
  EXPECT_TRUE(res.stop_asked);
  EXPECT_NEAR(res.stop_asked_t_s, 2.0, 0.01);
  EXPECT_EQ(res.stop_cause, control::StopCause::kSignal);
  EXPECT_EQ(res.fault, FaultCode::kNone);
  EXPECT_EQ(res.mode, SupervisorMode::kHeld);
  EXPECT_GT(tr.stopping_t_s, 0.0);
  EXPECT_GE(tr.held_t_s, tr.stopping_t_s);
  EXPECT_LT(res.loop.loop_s, 4.0);  // ended after the hold, not at 60 s
  EXPECT_FALSE(w.disabled_while_running);
}

// ---- fault paths: the supervisor's safe stop, the reason named, nothing disabled ----

struct FaultCase {
  const char* name;
  std::function<void(World&)> inject;
  std::vector<FaultCode> supervisor;  // acceptable first faults of the supervisor
  const char* reason;                 // in the backend's fault report (the device layer named it); nullptr: the
                                      // supervisor judged the readings themselves, the I/O recorded no stop fault
  const char* also = nullptr;         // and this in its fault report
  const char* cause = nullptr;        // in the supervisor's named cause (nullptr: the reason; an I/O fault's cause
                                      // is the backend's description of it)
};

void RunFaultCase(const FaultCase& fc) {
  SCOPED_TRACE(fc.name);
  World w;
  ASSERT_TRUE(w.Start()) << w.error;
  w.standing = true;
  w.inject_at_s = w.clock.Now() + 1.0;
  w.inject = [&] { fc.inject(w); };
  Trace tr;
  const double dt = Profile().control.period_s;
  CanSessionOptions so = Session(5.0);
  so.held_end_s = 1.0;  // hold a while: nothing may disable the drives while the loop holds
  const CanSessionResult res = RunCanSession(*w.backend, *w.controller, so, nullptr, nullptr,
                                             Observe(w, tr, Profile().safety.stop_decel_mps2, dt));
  ASSERT_TRUE(w.injected);
  EXPECT_TRUE(res.ever_active);
  // The supervisor's safe stop: a fault soon after the injection, stopping, then held; commands ramped to 0.
  ASSERT_GT(tr.fault_t_s, 0.0) << w.backend->FaultReport();
  EXPECT_LT(tr.fault_t_s, 1.0 + 0.5);
  EXPECT_LT(tr.fault_t_s, 5.0) << "the fault must come before the end-of-run stop";
  bool known = false;
  for (FaultCode c : fc.supervisor) known = known || c == tr.fault;
  EXPECT_TRUE(known) << "supervisor fault " << control::FaultName(tr.fault);
  EXPECT_EQ(tr.stop_cause, control::StopCause::kFault);
  const char* cause = fc.cause ? fc.cause : fc.reason;
  ASSERT_NE(cause, nullptr);
  EXPECT_NE(tr.cause_name.find(cause), std::string::npos) << "want '" << cause << "' in '" << tr.cause_name << "'";
  EXPECT_GE(tr.stopping_t_s, tr.fault_t_s);
  EXPECT_GT(tr.held_t_s, tr.stopping_t_s);
  EXPECT_EQ(res.mode, SupervisorMode::kHeld);
  EXPECT_TRUE(tr.mode_order_ok);
  EXPECT_LE(tr.worst_ramp_excess_mps, 1e-12);
  EXPECT_EQ(tr.max_cmd_after_held_mps, 0.0);
  EXPECT_LT(tr.max_z_drift_held_m, 0.01) << "Z held";
  EXPECT_FALSE(w.disabled_while_running) << "a drive was disabled under load";
  // The reason, named by the backend (or, for what the supervisor judges from the readings, no I/O stop fault).
  const std::string report = w.backend->FaultReport();
  if (fc.reason) {
    EXPECT_NE(report.find(fc.reason), std::string::npos) << "want '" << fc.reason << "' in:\n" << report;
  } else {
    EXPECT_EQ(report, "") << "the I/O layer judged what the supervisor judges";
  }
  if (fc.also) {
    EXPECT_NE(report.find(fc.also), std::string::npos) << "want '" << fc.also << "' in:\n" << report;
  }
  std::printf("%-22s supervisor %-20s cause: %s\n", fc.name, control::FaultName(tr.fault), tr.cause_name.c_str());
}

TEST(CanBackendFault, EmcyDuringRun) {
  RunFaultCase({"emcy", [](World& w) { w.d(Foot::kRight, Axis::kX).InjectFault(0x8611, 0x21); },
                {FaultCode::kDriveFault}, "right_x: emcy 0x8611 following_error", nullptr, "following_error"});
  // (the statusword's Fault comes a frame before the EMCY: the supervisor judges the drive's Fault state first,
  // and the EMCY code, a frame later, names the stop)
}

TEST(CanBackendFault, AnotherEmcyNamesItsOwnCause) {
  RunFaultCase({"emcy motor blocked", [](World& w) { w.d(Foot::kLeft, Axis::kZ).InjectFault(0x7121); },
                {FaultCode::kDriveFault}, "left_z: emcy 0x7121 motor_blocked", nullptr, "motor_blocked"});
}

TEST(CanBackendFault, HeartbeatLost) {
  RunFaultCase({"heartbeat lost", [](World& w) { w.d(Foot::kLeft, Axis::kZ).SetHeartbeatEnabled(false); },
                {FaultCode::kIoFault}, "left_z: heartbeat_lost"});
}

TEST(CanBackendFault, AtiStatusErrorBits) {
  RunFaultCase({"ati status", [](World& w) { w.sim.Ati(Foot::kLeft).SetStatus(0x8000 | (1u << 5)); },
                {FaultCode::kSensorFault}, "left_ft: ati_supply_too_low", nullptr, "ati_supply_too_low"});
}

// One test per ATI status bit (NETCANOEM manual, status word table): the sensor reports, the supervisor judges.
// Warning bits (0 watchdog reset, 14 CAN bus error) never stop the rig and are surfaced as warnings; every other
// bit stops it with the bit's name as the cause. Names written out here, not taken from the code under test.
struct StatusBitCase {
  int bit;
  bool warning;
  const char* name;
};
const StatusBitCase kStatusBits[] = {
    {0, true, "ati_watchdog_reset"},
    {1, false, "ati_dac_adc_too_high"},
    {2, false, "ati_dac_adc_too_low"},
    {3, false, "ati_artificial_ground_out_of_range"},
    {4, false, "ati_supply_too_high"},
    {5, false, "ati_supply_too_low"},
    {6, false, "ati_bad_active_calibration"},
    {7, false, "ati_eeprom_failure"},
    {8, false, "ati_configuration_invalid"},
    {9, false, "ati_reserved_status_bit"},
    {10, false, "ati_reserved_status_bit"},
    {11, false, "ati_temperature_too_high"},
    {12, false, "ati_temperature_too_low"},
    {13, false, "ati_reserved_status_bit"},
    {14, true, "ati_can_bus_error"},
    {15, false, "ati_any_error"},
};

class AtiStatusBit : public ::testing::TestWithParam<StatusBitCase> {};

TEST_P(AtiStatusBit, WarningBitsDoNotStopTheRigFaultBitsDoWithTheBitsName) {
  const StatusBitCase bc = GetParam();
  World w;
  ASSERT_TRUE(w.Start()) << w.error;
  w.standing = true;
  w.inject_at_s = w.clock.Now() + 0.5;
  w.inject = [&] { w.sim.Ati(Foot::kLeft).SetStatus(uint16_t(1u << bc.bit)); };
  Trace tr;
  std::string warning;
  const CycleObserver observe = Observe(w, tr, Profile().safety.stop_decel_mps2, 0.001);
  const CanSessionResult res = RunCanSession(
      *w.backend, *w.controller, Session(1.5), nullptr, nullptr,
      [&](double t, const runtime::RigReadings& r, const runtime::RigCommands& c, const control::ControllerOutput& o) {
        observe(t, r, c, o);
        if (o.warning.level == HealthLevel::kWarning && warning.empty()) warning = o.warning.cause_name;
      });
  ASSERT_TRUE(w.injected);
  if (bc.warning) {
    EXPECT_EQ(res.fault, FaultCode::kNone) << tr.cause_name;
    EXPECT_EQ(res.stop_cause, control::StopCause::kEndOfRun);  // ran to the end
    EXPECT_GE(tr.fault_t_s, 1.5 - 1e-9);
    EXPECT_EQ(warning, bc.name);
  } else {
    EXPECT_EQ(res.fault, FaultCode::kSensorFault);
    EXPECT_EQ(res.stop_cause, control::StopCause::kFault);
    EXPECT_EQ(tr.cause_name, bc.name);
    EXPECT_LT(tr.fault_t_s, 0.5 + 0.01);
    EXPECT_EQ(res.mode, SupervisorMode::kHeld);
  }
}

INSTANTIATE_TEST_SUITE_P(EveryBit, AtiStatusBit, ::testing::ValuesIn(kStatusBits),
                         [](const ::testing::TestParamInfo<StatusBitCase>& i) {
                           return "bit" + std::to_string(i.param.bit);
                         });

TEST(CanBackendFault, AtiRepliesLate) {
  RunFaultCase({"ati late",
                [](World& w) {
                  FrameFault late;
                  late.kind = FrameFault::Kind::kDelay;
                  late.id = ati::FrameId(w.FindAti(Foot::kRight).base_id, ati::kReadSg);
                  late.mask = 0x7FE;
                  late.delay_s = 0.0015;
                  late.count = 2;
                  w.sim.Bus(0).AddFault(late);
                },
                {FaultCode::kIoFault}, "right_ft: ati_late_reply"});
}

TEST(CanBackendFault, AtiRepliesOutOfOrder) {
  RunFaultCase({"ati out of order", [](World& w) { w.sim.Ati(Foot::kRight).SwapHalves(1); }, {FaultCode::kIoFault},
                "right_ft: ati_out_of_order"});
}

TEST(CanBackendFault, AtiSilent) {
  RunFaultCase({"ati silent", [](World& w) { w.sim.Ati(Foot::kLeft).SetSilent(true); },
                {FaultCode::kSensorStale}, nullptr, nullptr, "sensor_stale"});
}

TEST(CanBackendFault, DriveTpdoDropped) {
  RunFaultCase({"tpdo dropped",
                [](World& w) {
                  FrameFault drop;
                  drop.kind = FrameFault::Kind::kDrop;
                  drop.id = canopen::TpdoId(1, w.FindDrive(Foot::kRight, Axis::kZ).node_id);
                  w.sim.Bus(0).AddFault(drop);
                },
                {FaultCode::kIoFault}, "right_z: pdo_timeout"});
}

TEST(CanBackendFault, BusOffRecovered) {
  RunFaultCase({"bus off", [](World& w) { w.sim.Bus(1).InjectBusOff(/*restart_fails=*/false); },
                {FaultCode::kIoFault}, "bus left (can1): bus_off"});
}

TEST(CanBackendFault, BusOffForGood) {
  // The left drives lose the host: they quick-stop and hold by themselves (not disabled).
  RunFaultCase({"bus off for good", [](World& w) { w.sim.Bus(1).InjectBusOff(/*restart_fails=*/true); },
                {FaultCode::kIoFault}, "bus left (can1): bus_off", "bus left (can1): bus_restart_failed"});
}

TEST(CanBackendFault, EstopPressed) {
  RunFaultCase({"estop pressed", [](World& w) { w.sim.Estop()->SetPressed(true); },
                {FaultCode::kEstopPressed}, nullptr, nullptr, "estop_pressed"});
}

TEST(CanBackendFault, EstopHeartbeatLost) {
  RunFaultCase({"estop silent", [](World& w) { w.sim.Estop()->SetSilent(true); },
                {FaultCode::kEstopHeartbeatLost}, nullptr, nullptr, "estop_heartbeat_lost"});
}

TEST(CanBackendFault, LimitSwitch) {
  RunFaultCase({"limit switch", [](World& w) { w.d(Foot::kRight, Axis::kZ).SetDigitalInputs(cia402::kDiNegativeLimit); },
                {FaultCode::kLimitSwitch}, nullptr, nullptr, "limit_switch"});
}

TEST(CanBackendFault, ForceOutOfRange) {
  // Beyond the profile's safety.sensor_max_force_N in rig z: the sensor reports it as read, the supervisor stops.
  RunFaultCase({"force out of range",
                [](World& w) {
                  w.drive_wrench = false;  // the right platform now reads a load beyond the range, as read
                  const double w_rig[6] = {0, 0, -1.25 * Profile().safety.sensor_max_force_N, 0, 0, 0};
                  w.SetRigWrench(Foot::kRight, w_rig);
                },
                {FaultCode::kSensorOutOfRange}, nullptr, nullptr, "sensor_out_of_range"});
}

// ---- start-up failures: Start() false with the reason, nothing ever enabled ----

void ExpectStartFails(World& w, const char* want) {
  w.Build();
  EXPECT_FALSE(w.backend->Start(w.error));
  EXPECT_NE(w.error.find(want), std::string::npos) << "want '" << want << "' in:\n" << w.error;
  EXPECT_FALSE(w.ever_enabled);
  for (auto* d : w.sim.Drives()) EXPECT_NE(d->State(), DriveState::kOperationEnabled);
  EXPECT_EQ(w.backend->Outcome(), StopOutcome::kFailed);
  w.backend->Stop();  // nothing to stop: harmless
  EXPECT_EQ(w.backend->Outcome(), StopOutcome::kFailed);
}

TEST(CanBackendStart, NodeMissing) {
  World w;
  w.d(Foot::kLeft, Axis::kX).SetSilent(true);
  ExpectStartFails(w, "left_x: node_missing");
}

TEST(CanBackendStart, SdoAbort) {
  World w;
  w.d(Foot::kRight, Axis::kZ).InjectSdoAbort(0x1A00, 0, canopen::abort::kPdoLength);
  ExpectStartFails(w, "right_z: sdo_abort 0x06040042 pdo_length_exceeded (0x1A00:00)");
}

TEST(CanBackendStart, UnknownNode) {
  World w;
  cia402::SimDriveConfig c;
  c.node_id = 9;
  cia402::SimDrive stray(c);
  w.sim.Bus(0).Attach(&stray);
  ExpectStartFails(w, "bus right (can0): unknown_node (detail 0x9)");
}

TEST(CanBackendStart, UserOnThePlatformDuringTheTare) {
  World w;
  w.standing = true;
  ExpectStartFails(w, "tare_loaded");
}

TEST(CanBackendStart, InterfaceBusOff) {
  World w;
  w.sim.Bus(1).InjectBusOff(/*restart_fails=*/true);
  ExpectStartFails(w, "bus left (can1): bus_off");
}

TEST(CanBackendStart, EstopPressed) {
  World w;
  w.sim.Estop()->SetPressed(true);
  ExpectStartFails(w, "estop_pressed");
}

TEST(CanBackendStart, OverBudgetLayoutIsAClearErrorAndNothingEnables) {
  BusLayout L = LoadBusLayout(kProfile);
  L.buses[0].ati[0].poll_every_cycles = 1;
  World w(false, L);
  try {
    w.Build();
    FAIL() << "accepted an over-budget layout";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("bus right (can0): worst-case load 85.3 %"), std::string::npos) << m;
    EXPECT_NE(m.find("poll ATI right_ft every 2 cycles"), std::string::npos) << m;
  }
  for (int k = 0; k < 100; ++k) w.clock.Tick(0.001);
  EXPECT_FALSE(w.ever_enabled);
}

TEST(CanBackendStart, LayoutWithoutEstopOrWithADifferentPeriodIsRefused) {
  BusLayout L = LoadBusLayout(kProfile);
  L.buses[0].estop.period_s = 0.2;
  World a(false, L);
  EXPECT_THROW(a.Build(), InputError);
  L.buses[0].estop.present = false;
  World b(false, L);
  try {
    b.Build();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no E-stop receiver"), std::string::npos) << e.what();
  }
}

TEST(CanBackend, DryRunNeverEnables) {
  World w(/*dry_run=*/true);
  ASSERT_TRUE(w.Start()) << w.error;
  EXPECT_EQ(w.backend->Io().Phase(), RigIoPhase::kReady);
  CanSessionOptions o = Session(1.0);
  o.activate = false;
  const CanSessionResult res = RunCanSession(*w.backend, *w.controller, o);
  EXPECT_FALSE(res.ever_active);
  EXPECT_EQ(res.mode, SupervisorMode::kHeld);
  w.allow_disable = true;
  w.backend->Stop();
  EXPECT_FALSE(w.ever_enabled);
  EXPECT_EQ(w.backend->Outcome(), StopOutcome::kDisabled);
  for (auto* d : w.sim.Drives()) {
    EXPECT_EQ(d->State(), DriveState::kSwitchOnDisabled);
    EXPECT_EQ(d->VelocityCountsPerS(), 0.0);
  }
  EXPECT_TRUE(w.backend->Report().dry_run);
}

// ---- the mappings: units, direction, offset, limit switches, sensor axes ----

TEST(CanBackend, DirectionOffsetLimitsAndSensorAxesMapToTheRigFrame) {
  BusLayout L = LoadBusLayout(kProfile);
  DriveLayout& lx = L.buses[1].drives[0];
  ASSERT_EQ(lx.name, "left_x");
  lx.direction = -1;
  lx.position_offset_m = 0.25;
  AtiLayout& la = L.buses[1].ati[0];
  la.rig_from[0] = 1, la.rig_from[1] = 0, la.rig_from[2] = 2;  // rig_axes: [+y, -x, +z]
  la.rig_sign[0] = 1, la.rig_sign[1] = -1, la.rig_sign[2] = 1;
  World w(false, L);
  w.drive_wrench = false;
  w.d(Foot::kLeft, Axis::kX).SetPositionCounts(0.1 / World::MetresPerCount(Profile().x.drivetrain));
  ASSERT_TRUE(w.Start()) << w.error;
  // A wrench on the sensor, in its own axes: rig x = sensor y, rig y = -sensor x.
  w.sim.Ati(Foot::kLeft).SetWrench(ati::Wrench{30.0, -12.0, -400.0, 1.5, -2.5, 0.75});
  w.d(Foot::kLeft, Axis::kX).SetDigitalInputs(cia402::kDiNegativeLimit);
  runtime::RigReadings r;
  runtime::RigCommands c;
  c.axis[RigAxis{Foot::kLeft, Axis::kX}.Ordinal()] = {0.1, true};
  for (int k = 0; k < 20; ++k) {
    w.backend->Read(k * 0.001, r);
    w.backend->Write(k * 0.001, c);
  }
  const runtime::ForceReading& F = r.foot[1].force;
  const ati::Calibration& cal = w.sim.Ati(Foot::kLeft).Config().cal;
  EXPECT_NEAR(F.fx_N, -12.0, QuantBound(cal, 1));
  EXPECT_NEAR(F.fy_N, -30.0, QuantBound(cal, 0));
  EXPECT_NEAR(F.fz_N, -400.0, QuantBound(cal, 2));
  EXPECT_NEAR(F.tx_Nm, -2.5, QuantBound(cal, 4));
  EXPECT_NEAR(F.ty_Nm, -1.5, QuantBound(cal, 3));
  EXPECT_NEAR(F.tz_Nm, 0.75, QuantBound(cal, 5));
  // direction -1: +0.1 m/s in the rig is -0.1 m/s at the drive; x_rig = -x_drive + 0.25.
  const double mpc = World::MetresPerCount(Profile().x.drivetrain);
  EXPECT_NEAR(w.d(Foot::kLeft, Axis::kX).TargetVelocityCountsPerS() * mpc, -0.1, 1e-6);
  // (the reading is one SYNC older than the simulated encoder now: 0.1 mm at 0.1 m/s)
  EXPECT_NEAR(r.foot[1].x.position_m, -w.d(Foot::kLeft, Axis::kX).PositionCounts() * mpc + 0.25, 2e-4);
  EXPECT_NEAR(r.foot[1].x.velocity_mps, 0.1, 0.03);  // following through the drive's 5 ms lag
  // ... and its negative limit switch is the rig's upper one.
  EXPECT_TRUE(r.foot[1].x.limit_max);
  EXPECT_FALSE(r.foot[1].x.limit_min);
  // The right foot (identity mapping, direction +1) for comparison.
  EXPECT_FALSE(r.foot[0].x.limit_max || r.foot[0].x.limit_min);
}

TEST(CanBackend, RigAxesParseAndRefuseReflections) {
  const std::string base = R"(bus:
  buses:
    - name: right
      interface: can0
      bitrate_bps: 1000000
      cycle_s: 0.001
      ati:
        - {name: ft, base_id: 0x11, foot: right, rig_axes: AXES}
)";
  auto with = [&](const std::string& axes) {
    std::string s = base;
    s.replace(s.find("AXES"), 4, axes);
    return ParseBusLayoutText(s, "test.yaml");
  };
  const BusLayout ok = with("[+y, -x, +z]");
  const AtiLayout& a = ok.buses[0].ati[0];
  const double s[6] = {1, 2, 3, 4, 5, 6};
  double r[6], back[6];
  a.SensorToRig(s, r);
  EXPECT_EQ(r[0], 2);
  EXPECT_EQ(r[1], -1);
  EXPECT_EQ(r[2], 3);
  EXPECT_EQ(r[3], 5);
  EXPECT_EQ(r[4], -4);
  a.RigToSensor(r, back);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(back[i], s[i]);
  EXPECT_NO_THROW(with("[-x, -y, +z]"));
  for (const char* bad : {"[+y, +x, +z]", "[-x, +y, +z]", "[+x, +x, +z]", "[+x, +y]", "[x, +y, +z]", "[+w, +y, +z]"}) {
    try {
      with(bad);
      ADD_FAILURE() << "accepted " << bad;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("test.yaml:8:"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("rig_axes"), std::string::npos) << e.what();
    }
  }
}

// ---- no allocation in Read / Write (the simulated buses and devices are not counted) ----

class UncountedBus : public CanBus {
 public:
  explicit UncountedBus(CanBus& b) : b_(b) {}
  bool TryRead(CanFrame& out) override { PauseCounting p; return b_.TryRead(out); }
  bool TryWrite(const CanFrame& f) override { PauseCounting p; return b_.TryWrite(f); }
  BusState State() const override { return b_.State(); }
  BusStats Stats() const override { return b_.Stats(); }
  bool Restart() override { PauseCounting p; return b_.Restart(); }
  const char* Name() const override { return b_.Name(); }

 private:
  CanBus& b_;
};

class UncountedClock : public BusClock {
 public:
  explicit UncountedClock(BusClock& c) : c_(c) {}
  double Tick(double cycle_s) override { PauseCounting p; return c_.Tick(cycle_s); }
  double AtLoopTime(double t) noexcept override { PauseCounting p; return c_.AtLoopTime(t); }
  double Now() const noexcept override { return c_.Now(); }

 private:
  BusClock& c_;
};

TEST(CanBackend, ReadAndWriteDoNotAllocate) {
  World w;
  UncountedBus b0(w.sim.Bus(0)), b1(w.sim.Bus(1));
  UncountedClock clock(w.clock);
  CanRigBackend backend(w.layout, {&b0, &b1}, &clock, w.options);
  std::string err;
  ASSERT_TRUE(backend.Start(err)) << err;
  runtime::RigController ctl(control::ParamsFromProfile(Profile()), 0.0);
  ctl.RequestActivate();
  w.standing = true;
  runtime::RigReadings r;
  runtime::RigCommands c;
  long cycles = 0;
  g_allocs = 0;
  g_counting = true;
  for (int k = 0; k < 3000; ++k) {
    const double t = k * 0.001;
    if (k == 1500) ctl.RequestStop(control::StopCause::kOperator);
    backend.Read(t, r);
    ctl.Cycle(t, r, c);
    backend.Write(t, c);
    ++cycles;
  }
  g_counting = false;
  EXPECT_EQ(g_allocs.load(), 0) << "allocations in " << cycles << " cycles";
  EXPECT_EQ(ctl.output().mode, SupervisorMode::kHeld);  // the stop request went through, allocation-free
}

}  // namespace
}  // namespace forcebot::can
