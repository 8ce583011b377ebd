// Proves the combined control step allocates nothing: this binary links the allocation counter
// (control/common/alloc_counter.hpp) and runs 10000 steps of a scripted walk (phases, heel strikes, terrain steps,
// speed, a safe stop, reset and re-activation) with the counter armed only around Step().
#include <gtest/gtest.h>

#include "control/common/alloc_counter.hpp"
#include "control/core/controller.hpp"
#include "control/core/test_gantries.hpp"

namespace forcebot::control {
namespace {

using forcebot::test::AllocationCount;
using forcebot::test::ArmAllocationCounter;
using forcebot::test::DisarmAllocationCounter;

TEST(ControllerAlloc, TheCounterSeesAnAllocation) {
  const long before = AllocationCount();
  ArmAllocationCounter();
  int* volatile p = new int(3);
  DisarmAllocationCounter();
  delete p;
  EXPECT_EQ(AllocationCount() - before, 1);
}

TEST(ControllerAlloc, TenThousandStepsAllocateNothing) {
  profile::RigProfile prof;
  prof.x.limits.min_m = -0.5;
  prof.x.limits.max_m = 0.5;
  prof.z.limits.min_m = 0.0;
  prof.z.limits.max_m = 0.5;
  prof.walking.speed_mode = "dynamic";
  ControllerParams p = ParamsFromProfile(prof);
  const double heights[] = {0.03, -0.02, 0.0, 0.05};
  UseUnevenTerrain(p, heights, 4, true);
  p.walking.assist.enabled = true;
  test::IdealGantries r(p);
  test::VirtualUser u;
  u.push_x_N = -15.0;
  r.Activate();
  long steps = 0, strikes = 0, stops = 0;
  Foot foot = Foot::kRight;
  double next_step_t = 0.2;
  const long before = AllocationCount();
  while (steps < 10000) {
    if (r.t >= next_step_t && u.leg[Foot::kRight] == test::VirtualUser::Leg::kLoaded &&
        u.leg[Foot::kLeft] == test::VirtualUser::Leg::kLoaded) {
      u.leg[foot] = test::VirtualUser::Leg::kPull;
      foot = OtherFoot(foot);
    }
    if (steps == 7000) r.in.estop_pressed = true;  // a safe stop ...
    if (steps == 7001) r.in.estop_pressed = false;
    if (steps == 8000) r.in.reset_request = true;  // ... reset and walk on
    if (steps == 8002) r.in.activate_request = true;
    u.Apply(r);
    ArmAllocationCounter();
    r.Tick();  // Tick = fill the input + Step + move the platforms (no allocation in the harness either)
    DisarmAllocationCounter();
    ++steps;
    for (const FootOutput& f : r.out.foot) {
      if (f.heel_strike) {
        ++strikes;
        next_step_t = r.t + 0.1;
      }
    }
    if (r.out.mode == SupervisorMode::kHeld) ++stops;
  }
  EXPECT_EQ(AllocationCount() - before, 0);
  EXPECT_GE(strikes, 6);  // the loop really walked
  EXPECT_GT(stops, 0);    // and really went through a safe stop
  EXPECT_EQ(r.out.mode, SupervisorMode::kActive);
}

}  // namespace
}  // namespace forcebot::control
