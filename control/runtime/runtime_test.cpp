// Tests of the runtime: the loop's cycle count, deadlines and overrun counting; the rig log's CSV
// round trip and its bad-input errors; the readings/commands glue; no allocation in a cycle.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <new>
#include <thread>

#include "control/common/alloc_counter.hpp"
#include "control/common/input_error.hpp"
#include "control/runtime/loop.hpp"
#include "control/runtime/rig_controller.hpp"
#include "control/runtime/rig_log.hpp"


namespace forcebot::runtime {
namespace {

// A backend that stands still: a user standing on both platforms, a healthy heartbeat, stamps now.
class StillBackend : public RigBackend {
 public:
  bool Start(std::string&) override { return true; }
  void Read(double t_s, RigReadings& out) noexcept override {
    out.t_s = t_s;
    for (auto& f : out.foot) {
      f.x.position_m = 0.0;
      f.z.position_m = 0.1;
      f.force = {};
      f.force.fz_N = -450;
      f.force.stamp_s = t_s;
      f.force.valid = true;
      f.force.seq = ++seq;
    }
    out.estop_heartbeat_s = t_s;
    ++reads;
  }
  void Write(double t_s, const RigCommands& c) noexcept override {
    last = c;
    last_t = t_s;
    ++writes;
  }
  void Stop() override {}
  int reads = 0, writes = 0;
  std::uint32_t seq = 0;
  RigCommands last{};
  double last_t = -1;
};

TEST(Loop, RunsDurationOverPeriodCyclesOnLoopTime) {
  StillBackend b;
  StepTimer timer;
  LoopOptions o;
  o.period_s = 0.001;
  o.duration_s = 0.25;
  std::vector<double> times;
  times.reserve(300);
  const LoopStats s = RunLoop(b, [&](double t, const RigReadings&, RigCommands&) { times.push_back(t); return true; },
                              o, timer);
  EXPECT_EQ(s.cycles, 250u);
  EXPECT_EQ(b.reads, 250);
  EXPECT_EQ(b.writes, 250);
  ASSERT_EQ(times.size(), 250u);
  EXPECT_DOUBLE_EQ(times[1] - times[0], 0.001);
  EXPECT_DOUBLE_EQ(times.back(), 0.249);
  EXPECT_DOUBLE_EQ(s.loop_s, 0.25);
  EXPECT_GT(s.realtime_factor, 1.0);  // no sleeping: faster than real time
}

TEST(Loop, StopsWhenTheCycleSaysSoOrTheFlagIsSet) {
  StillBackend b;
  StepTimer timer;
  LoopOptions o;
  o.duration_s = 1.0;
  int n = 0;
  const LoopStats s = RunLoop(b, [&](double, const RigReadings&, RigCommands&) { return ++n < 10; }, o, timer);
  EXPECT_EQ(s.cycles, 10u);
  EXPECT_TRUE(s.stopped_early);
  std::atomic<bool> stop{true};
  StepTimer timer2;
  const LoopStats s2 = RunLoop(b, [&](double, const RigReadings&, RigCommands&) { return true; }, o, timer2, &stop);
  EXPECT_EQ(s2.cycles, 0u);
  EXPECT_TRUE(s2.stopped_early);
}

// Real-time mode keeps absolute deadlines: 30 cycles of 2 ms take >= 58 ms of wall time, and a cycle
// that works for 5 ms is counted as an overrun.
TEST(Loop, RealtimeSleepsToDeadlinesAndCountsOverruns) {
  StillBackend b;
  StepTimer timer;
  LoopOptions o;
  o.period_s = 0.002;
  o.duration_s = 0.06;
  o.realtime = true;
  int k = 0;
  const LoopStats s = RunLoop(
      b,
      [&](double, const RigReadings&, RigCommands&) {
        if (++k == 10) std::this_thread::sleep_for(std::chrono::milliseconds(5));
        return true;
      },
      o, timer);
  EXPECT_EQ(s.cycles, 30u);
  EXPECT_GE(s.wall_s, 0.058);
  EXPECT_GE(s.overruns, 1u);
  EXPECT_GE(s.step_max_us, 4000.0);
}

// The wake-up histogram: every real-time cycle records one wake-up, ordered quantiles; none off real time.
TEST(Loop, RealtimeRecordsAWakeupPerCycle) {
  StillBackend b;
  auto timer = std::make_unique<StepTimer>();
  auto wakeup = std::make_unique<StepTimer>();
  LoopOptions o;
  o.period_s = 0.002;
  o.duration_s = 0.04;
  o.realtime = true;
  const LoopStats s =
      RunLoop(b, [&](double, const RigReadings&, RigCommands&) { return true; }, o, *timer, nullptr, wakeup.get());
  EXPECT_EQ(s.cycles, 20u);
  EXPECT_EQ(s.wakeups, 20u);
  EXPECT_EQ(wakeup->count(), 20u);
  EXPECT_GE(s.wakeup_median_us, 0.0);
  EXPECT_LE(s.wakeup_median_us, s.wakeup_p99_us);
  EXPECT_LE(s.wakeup_p99_us, s.wakeup_p999_us);
  EXPECT_LE(s.wakeup_p999_us, s.wakeup_max_us + 0.05);
  auto wakeup2 = std::make_unique<StepTimer>();
  o.realtime = false;
  const LoopStats f =
      RunLoop(b, [&](double, const RigReadings&, RigCommands&) { return true; }, o, *timer, nullptr, wakeup2.get());
  EXPECT_EQ(f.wakeups, 0u);
  EXPECT_EQ(f.wakeup_max_us, 0.0);
}

// p99.9 on synthetic latencies: a tail of 0.2 % at 200 us over 20 us moves p99.9 (rank 99 900 of 100 000) into
// the tail; a tail of 0.05 % leaves it at 20 us (and p99 and the median there in both), the max at the tail.
TEST(StepTimer, TheTailQuantileOfSyntheticLatencies) {
  for (const int tail : {200, 50}) {
    auto t = std::make_unique<StepTimer>();
    for (int i = 0; i < 100000 - tail; ++i) t->Add(20.0);
    for (int i = 0; i < tail; ++i) t->Add(200.0);
    LoopStats s;
    SummariseWakeups(*t, s);
    EXPECT_EQ(s.wakeups, 100000u);
    EXPECT_NEAR(s.wakeup_median_us, 20.0, 0.06);
    EXPECT_NEAR(s.wakeup_p99_us, 20.0, 0.06);
    EXPECT_NEAR(s.wakeup_p999_us, tail > 100 ? 200.0 : 20.0, 0.06) << tail;
    EXPECT_DOUBLE_EQ(s.wakeup_max_us, 200.0);
  }
  // Uniform 0.1 .. 1000 us: quantile q at q x 1000 us to a bin.
  auto u = std::make_unique<StepTimer>();
  for (int i = 1; i <= 10000; ++i) u->Add(0.1 * i);
  EXPECT_NEAR(u->Quantile(0.5), 500.0, 0.1);
  EXPECT_NEAR(u->Quantile(0.99), 990.0, 0.1);
  EXPECT_NEAR(u->Quantile(0.999), 999.0, 0.1);
}

TEST(StepTimer, QuantilesOfKnownSamples) {
  StepTimer t;
  for (int i = 1; i <= 100; ++i) t.Add(i);  // 1..100 us
  EXPECT_NEAR(t.Quantile(0.5), 50.0, 1.0);
  EXPECT_NEAR(t.Quantile(0.99), 99.0, 1.0);
  EXPECT_DOUBLE_EQ(t.max_us(), 100.0);
}

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("forcebot_runtime_" + name)).string();
}

TEST(RigLog, CsvRoundTripWithExactColumns) {
  std::vector<RigLogRow> rows(100);
  for (int i = 0; i < 100; ++i) {
    rows[i].t_s = i * 0.001;
    rows[i].r.phase = i % 2;
    rows[i].r.fx_N = 1.25 * i;
    rows[i].l.vz_cmd_mps = -0.001 * i;
    rows[i].walk_speed_mps = 0.4;
    rows[i].fault = i == 99 ? 3 : 0;
  }
  const std::string path = TempPath("roundtrip.csv");
  WriteRigLogCsv(rows, path);
  std::ifstream f(path);
  std::string header;
  std::getline(f, header);
  EXPECT_EQ(header,
            "t_s,r_phase,r_fx_N,r_fz_N,r_x_m,r_z_m,r_vx_mps,r_vz_mps,r_vx_cmd_mps,r_vz_cmd_mps,l_phase,l_fx_N,l_fz_N,"
            "l_x_m,l_z_m,l_vx_mps,l_vz_mps,l_vx_cmd_mps,l_vz_cmd_mps,walk_speed_mps,travel_x_m,travel_z_m,fault,stop");
  const RigLogTable t = ReadRigLogCsv(path);
  EXPECT_EQ(t.rows, 100u);
  EXPECT_NEAR(t.dt_s, 0.001, 1e-9);
  EXPECT_DOUBLE_EQ(t.Column("r_fx_N")[40], 50.0);
  EXPECT_DOUBLE_EQ(t.Column("l_vz_cmd_mps")[7], -0.007);
  EXPECT_DOUBLE_EQ(t.Column("fault")[99], 3.0);
  EXPECT_DOUBLE_EQ(t.Column("r_phase")[3], 1.0);
}

void WriteText(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

std::string ErrorOf(const std::string& path, const RigLogReadOptions& o = {}) {
  try {
    ReadRigLogCsv(path, o);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(RigLog, BadInputNamesWhatAndWhere) {
  const std::string p = TempPath("bad.csv");
  EXPECT_NE(ErrorOf("/nonexistent/log.csv").find("cannot open"), std::string::npos);
  WriteText(p, "t_s,r_vx_mps\n0,1\n0.001,2\n");
  RigLogReadOptions need;
  need.required = {"r_vx_mps", "r_vx_cmd_mps"};
  EXPECT_NE(ErrorOf(p, need).find("missing column(s): r_vx_cmd_mps"), std::string::npos);
  WriteText(p, "t_s,a\n0,1\n0.001,x2\n");
  EXPECT_NE(ErrorOf(p).find(":3: column a: 'x2' is not a number"), std::string::npos);
  WriteText(p, "t_s,a\n0,1\n0.001,2,3\n");
  EXPECT_NE(ErrorOf(p).find(":3: 3 cells"), std::string::npos);
  WriteText(p, "t_s,a\n0,1\n0.001,2\n0.0005,2\n");
  EXPECT_NE(ErrorOf(p).find("time does not increase"), std::string::npos);
  WriteText(p, "t_s,a\n0,1\n0.001,2\n0.002,2\n0.004,2\n0.005,2\n");
  EXPECT_NE(ErrorOf(p).find("non-uniform time"), std::string::npos);
  std::string text = "t_s,a\n";
  for (int i = 0; i < 20; ++i) text += std::to_string(i * 0.001) + "," + (i >= 5 && i < 12 ? "nan" : "1") + "\n";
  WriteText(p, text);
  RigLogReadOptions need_a;
  need_a.required = {"a"};
  EXPECT_NE(ErrorOf(p, need_a).find("column a: a run of more than 5 NaN"), std::string::npos);
  EXPECT_EQ(ErrorOf(p), "");  // a NaN run in a column nobody needs is fine
}

TEST(RigLog, AppendDropsPastCapacityWithoutAllocating) {
  RigLog log(10);
  const forcebot::test::AllocationScope counted;
  for (int i = 0; i < 15; ++i) log.Append(RigLogRow{});
  EXPECT_EQ(counted.Count(), 0);
  EXPECT_EQ(log.rows().size(), 10u);
  EXPECT_EQ(log.dropped(), 5u);
}

TEST(Glue, ReadingsAndHealthReachTheSupervisorUnjudged) {
  RigReadings r{};
  r.foot[0].force.valid = false;
  r.foot[1].force = {1, 0, -400, 0, 0, 0, 0.5, 7, 0x80, {HealthLevel::kFault, 7, "ati_eeprom_failure"}, true};
  control::ControllerInput in{};
  ToControllerInput(r, in);
  EXPECT_TRUE(std::isinf(in.foot[Foot::kRight].sensor_t_s));  // never arrived: the supervisor sees it stale
  EXPECT_DOUBLE_EQ(in.foot[Foot::kLeft].force_x_N, 1.0);     // no layer below the supervisor turns a value into NaN
  EXPECT_DOUBLE_EQ(in.foot[Foot::kLeft].force_z_N, -400.0);
  EXPECT_EQ(in.foot[Foot::kLeft].sensor_health.level, HealthLevel::kFault);
  EXPECT_STREQ(in.foot[Foot::kLeft].sensor_health.cause_name, "ati_eeprom_failure");
  r.io = {HealthLevel::kFault, 1, "bus_off"};
  ToControllerInput(r, in);
  EXPECT_EQ(in.io.level, HealthLevel::kFault);
  EXPECT_STREQ(in.io.cause_name, "bus_off");
}

// A stop request is an input: the supervisor's safe stop with the cause named, nothing latched, reset accepted.
TEST(RigController, AStopRequestIsASafeStopWithItsCauseAndNoFault) {
  RigController rc(control::ControllerParams{}, 0.0);
  StillBackend b;
  RigReadings r{};
  RigCommands c{};
  rc.RequestActivate();
  for (int k = 0; k < 2000; ++k) {
    if (k == 1000) rc.RequestStop(control::StopCause::kEndOfRun);
    b.Read(k * 0.001, r);
    rc.Cycle(k * 0.001, r, c);
  }
  EXPECT_EQ(rc.output().mode, control::SupervisorMode::kHeld);
  EXPECT_EQ(rc.output().stop_cause, control::StopCause::kEndOfRun);
  EXPECT_EQ(rc.output().fault, control::FaultCode::kNone);
  rc.RequestReset();
  b.Read(2.0, r);
  rc.Cycle(2.0, r, c);
  EXPECT_EQ(rc.output().mode, control::SupervisorMode::kInactive);
  EXPECT_EQ(rc.output().stop_cause, control::StopCause::kNone);
}

control::ControllerParams TestParams() {
  control::ControllerParams p;  // the controller's defaults
  return p;
}

// The supervisor's word reaches the drives, and drives stay enabled (holding) in every mode.
TEST(Glue, CommandsKeepDrivesEnabledAndFollowTheOutput) {
  control::ControllerOutput out{};
  out.foot[Foot::kRight].vx_cmd_mps = -0.4;
  out.foot[Foot::kLeft].vz_cmd_mps = 0.2;
  RigCommands c{};
  ToRigCommands(out, c);
  EXPECT_DOUBLE_EQ(c.axis[0].velocity_mps, -0.4);
  EXPECT_DOUBLE_EQ(c.axis[3].velocity_mps, 0.2);
  for (const auto& a : c.axis) EXPECT_TRUE(a.enable);
}

TEST(RigController, ACycleAllocatesNothingAndActivates) {
  RigController rc(TestParams(), 0.0);
  StillBackend b;
  RigReadings r{};
  RigCommands c{};
  rc.RequestActivate();
  const forcebot::test::AllocationScope counted;
  for (int k = 0; k < 5000; ++k) {
    b.Read(k * 0.001, r);
    rc.Cycle(k * 0.001, r, c);
  }
  EXPECT_EQ(counted.Count(), 0);
  EXPECT_EQ(rc.output().mode, control::SupervisorMode::kActive) << control::FaultName(rc.output().fault);
  const RigLogRow row = MakeLogRow(r, rc.output());
  EXPECT_DOUBLE_EQ(row.r.fz_N, -450.0);
  EXPECT_EQ(row.fault, 0);
}

}  // namespace
}  // namespace forcebot::runtime
