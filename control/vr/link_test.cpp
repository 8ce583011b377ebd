// The loop side of the VR link: the triple buffer and the SPSC queue across threads; a RigController cycle with
// the link attached allocates nothing (this binary counts every operator new); VR link lost reaches the supervisor as
// its named fault and latches until a reset; the VR stop is the controller's stop request with cause kVr (named
// vr_stop in the state message); a step height goes to the foot in swing.
#include <gtest/gtest.h>

#include <cmath>
#include <thread>

#include <nlohmann/json.hpp>

#include "control/common/alloc_counter.hpp"
#include "control/core/supervisor.hpp"
#include "control/profile/profile_io.hpp"
#include "control/vr/link.hpp"
#include "control/vr/protocol.hpp"

namespace forcebot::vr {
namespace {

using control::FaultCode;
using control::SupervisorMode;

TEST(TripleBuffer, TheReaderAlwaysSeesAWholeLatestValue) {
  struct Pair { std::uint64_t a = 0, b = 0; };
  TripleBuffer<Pair> tb;
  constexpr std::uint64_t kN = 200000;
  std::thread writer([&] {
    for (std::uint64_t i = 1; i <= kN; ++i) {
      tb.Back() = {i, 2 * i};
      tb.Publish();
    }
  });
  std::uint64_t last = 0, torn = 0, backwards = 0;
  while (last < kN) {
    if (!tb.Update()) continue;
    const Pair p = tb.Front();
    if (p.b != 2 * p.a) ++torn;
    if (p.a < last) ++backwards;
    last = p.a;
  }
  writer.join();
  EXPECT_EQ(torn, 0u);
  EXPECT_EQ(backwards, 0u);
  EXPECT_FALSE(tb.Update());  // nothing newer than the last value
}

TEST(SpscQueue, KeepsOrderAcrossThreadsAndRefusesWhenFull) {
  SpscQueue<std::uint64_t, 64> q;
  for (std::uint64_t i = 0; i < 63; ++i) ASSERT_TRUE(q.TryPush(i));
  EXPECT_FALSE(q.TryPush(99));  // capacity N - 1
  std::uint64_t v = 0;
  for (std::uint64_t i = 0; i < 63; ++i) {
    ASSERT_TRUE(q.TryPop(v));
    EXPECT_EQ(v, i);
  }
  EXPECT_FALSE(q.TryPop(v));
  constexpr std::uint64_t kN = 100000;
  std::thread producer([&] {
    for (std::uint64_t i = 0; i < kN;)
      if (q.TryPush(i)) ++i;
  });
  std::uint64_t expect = 0, bad = 0;
  while (expect < kN)
    if (q.TryPop(v)) bad += v != expect++;
  producer.join();
  EXPECT_EQ(bad, 0u);
}

// A user standing on both platforms, everything healthy.
runtime::RigReadings Standing(double t_s) {
  runtime::RigReadings r;
  r.t_s = t_s;
  for (auto& f : r.foot) {
    f.z.position_m = 0.1;
    f.force.fz_N = -450;
    f.force.stamp_s = t_s;
    f.force.valid = true;
  }
  r.estop_heartbeat_s = t_s;
  return r;
}

struct Rig {
  Rig() : controller(control::ParamsFromProfile(profile::LoadProfileOrThrow(
                         std::string(FORCEBOT_SOURCE_DIR) + "/data/rig/forcebot.yaml")), 0.0) {
    controller.SetHook(&link);
    controller.RequestActivate();
  }
  // Runs cycles until t_end_s; heartbeats every period_s when hb_period_s > 0.
  void Run(double t_end_s, double hb_period_s) {
    for (; t_s < t_end_s - 1e-9; t_s += 0.001) {
      if (hb_period_s > 0 && t_s >= next_hb_s) {
        link.Heartbeat();
        next_hb_s = t_s + hb_period_s;
      }
      controller.Cycle(t_s, Standing(t_s), commands);
    }
  }
  VrLink link;
  runtime::RigController controller;
  runtime::RigCommands commands;
  double t_s = 0, next_hb_s = 0;
};

TEST(VrLink, ACycleWithTheLinkAllocatesNothing) {
  Rig rig;
  rig.Run(0.05, 0.1);
  const long before = forcebot::test::AllocationCount();
  forcebot::test::ArmAllocationCounter();
  for (int k = 0; k < 3000; ++k) {
    if (k % 100 == 0) rig.link.Heartbeat();
    if (k % 7 == 0) rig.link.PushInput({InputKind::kStepHeight, static_cast<std::uint8_t>(k & 1), false, 0.05, 0});
    if (k % 11 == 0) rig.link.PushInput({InputKind::kContact, 0, true, 0, 0.001 * k});
    if (k % 500 == 0) rig.link.PushInput({InputKind::kSlope, 0, false, k % 1000 == 0 ? 5.0 : 0.0, 0});
    rig.controller.Cycle(rig.t_s, Standing(rig.t_s), rig.commands);
    rig.t_s += 0.001;
  }
  rig.link.RequestStop();
  rig.controller.Cycle(rig.t_s, Standing(rig.t_s), rig.commands);
  forcebot::test::DisarmAllocationCounter();
  EXPECT_EQ(forcebot::test::AllocationCount() - before, 0);
  EXPECT_EQ(rig.controller.output().stop_cause, control::StopCause::kVr);  // and the cycles did run
  EXPECT_GT(rig.link.inputs().size(), 600u);  // every input taken is logged (in preallocated room)
}

TEST(VrLink, NoHeartbeatYetIsNoVrSideAndNoFault) {
  Rig rig;
  rig.Run(2.0, 0);
  EXPECT_EQ(rig.controller.output().fault, FaultCode::kNone);
  EXPECT_EQ(rig.controller.output().mode, SupervisorMode::kActive);
}

TEST(VrLink, HeartbeatLostStopsWithVrLinkLostFlatGroundAndLatchesUntilReset) {
  Rig rig;
  const double timeout_s = rig.controller.params().supervisor.vr_heartbeat_timeout_s;
  rig.link.PushInput({InputKind::kStepHeight, 0, false, 0.08, 0});
  rig.Run(1.0, 0.1);  // 10 Hz heartbeats: fine
  ASSERT_EQ(rig.controller.output().fault, FaultCode::kNone);
  // The heartbeats stop at t = 0.9 s (the last one): lost after the profile's timeout, not before.
  rig.Run(0.9 + timeout_s - 0.01, 0);
  EXPECT_EQ(rig.controller.output().fault, FaultCode::kNone);
  rig.Run(0.9 + timeout_s + 0.01, 0);
  EXPECT_EQ(rig.controller.output().fault, FaultCode::kVrLinkLost);
  // Stopping, or already held: the user has stood for 1.9 s, so the user-stop law had brought the belt to rest.
  EXPECT_TRUE(rig.controller.output().mode == SupervisorMode::kStopping ||
              rig.controller.output().mode == SupervisorMode::kHeld);
  EXPECT_EQ(rig.controller.output().walk_speed_mps, 0.0);
  rig.Run(rig.t_s + 1.0, 0);
  EXPECT_EQ(rig.controller.output().mode, SupervisorMode::kHeld);
  // The VR side's terrain is forgotten: flat virtual ground (height 0) under both feet.
  const VrSnapshot* s = rig.link.TakeSnapshot();
  ASSERT_NE(s, nullptr);
  EXPECT_EQ(s->feet[0].next_step_height_m, 0.0);
  EXPECT_EQ(s->fault, static_cast<std::uint8_t>(FaultCode::kVrLinkLost));
  // A reset while the link is still lost is refused; heartbeats back, then a reset: inactive, then activate.
  rig.controller.RequestReset();
  rig.Run(rig.t_s + 0.1, 0);
  EXPECT_EQ(rig.controller.output().mode, SupervisorMode::kHeld);
  rig.next_hb_s = rig.t_s;
  rig.Run(rig.t_s + 0.2, 0.1);
  EXPECT_EQ(rig.controller.output().mode, SupervisorMode::kHeld);  // reconnecting alone does not resume
  rig.controller.RequestReset();
  rig.Run(rig.t_s + 0.1, 0.1);
  EXPECT_EQ(rig.controller.output().mode, SupervisorMode::kInactive);
  rig.controller.RequestActivate();
  rig.Run(rig.t_s + 0.1, 0.1);
  EXPECT_EQ(rig.controller.output().mode, SupervisorMode::kActive);
}

TEST(VrLink, StopIsTheControllersSafeStopWithCauseVr) {
  Rig rig;
  rig.Run(0.5, 0.1);
  ASSERT_EQ(rig.controller.output().mode, SupervisorMode::kActive);
  rig.link.RequestStop();
  rig.Run(0.502, 0.1);
  EXPECT_EQ(rig.controller.output().stop_cause, control::StopCause::kVr);
  EXPECT_EQ(rig.controller.output().fault, FaultCode::kNone);  // a request, not a fault: nothing latches
  EXPECT_EQ(rig.controller.output().mode, SupervisorMode::kStopping);
  rig.Run(2.0, 0.1);
  EXPECT_EQ(rig.controller.output().mode, SupervisorMode::kHeld);
  for (const auto& a : rig.commands.axis) {
    EXPECT_EQ(a.velocity_mps, 0.0);
    EXPECT_TRUE(a.enable);  // holds, never drops
  }
  // The state message names it vr_stop.
  const VrSnapshot* s = rig.link.TakeSnapshot();
  ASSERT_NE(s, nullptr);
  std::uint64_t next_event = s->event_count;
  EXPECT_EQ(nlohmann::json::parse(EncodeState(*s, &next_event))["fault"], "vr_stop");
}

TEST(VrLink, AStopBeforeTheControllerIsAttachedStopsItsFirstCycle) {
  VrLink link;
  link.RequestStop();
  runtime::RigController rc(control::ParamsFromProfile(profile::LoadProfileOrThrow(
                                std::string(FORCEBOT_SOURCE_DIR) + "/data/rig/forcebot.yaml")),
                            0.0);
  rc.SetHook(&link);
  runtime::RigCommands c;
  rc.Cycle(0.0, runtime::RigReadings{}, c);
  EXPECT_EQ(rc.last_input().stop_request, control::StopCause::kVr);
  rc.Cycle(0.001, runtime::RigReadings{}, c);
  EXPECT_EQ(rc.last_input().stop_request, control::StopCause::kNone);  // one request, taken once
}

TEST(VrLink, SnapshotCarriesTheCycleAndEveryEventInOrder) {
  VrLink link;
  runtime::RigReadings r = Standing(0.0);
  control::ControllerOutput out;
  std::uint64_t strikes = 0;
  for (int k = 0; k < 100; ++k) {
    r.foot[0].x.position_m = 0.001 * k;
    out.foot[Foot::kRight].heel_strike = k % 3 == 0;
    out.foot[Foot::kRight].event_t_s = 0.001 * k;
    strikes += k % 3 == 0;
    link.AfterStep(0.001 * k, r, out);
  }
  const VrSnapshot* s = link.TakeSnapshot();
  ASSERT_NE(s, nullptr);
  EXPECT_EQ(s->seq, 100u);
  EXPECT_DOUBLE_EQ(s->feet[0].x_m, 0.099);
  EXPECT_EQ(s->event_count, strikes);
  const GaitEvent& last = s->events[(s->event_count - 1) % VrSnapshot::kEventRing];
  EXPECT_DOUBLE_EQ(last.t_s, 0.099);
  EXPECT_EQ(last.kind, EventKind::kHeelStrike);
}

}  // namespace
}  // namespace forcebot::vr
