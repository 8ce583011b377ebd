// Proves the combined control step allocates nothing: this binary replaces the global operator new / delete
// with counting versions and runs 10000 steps of a scripted walk (phases, heel strikes, terrain steps, speed,
// a safe stop, reset and re-activation) with the counter armed only around Step().
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "control/core/controller.hpp"
#include "control/core/test_gantries.hpp"

namespace {
std::atomic<bool> g_armed{false};
std::atomic<long> g_news{0};
}  // namespace

void* operator new(std::size_t n) {
  if (g_armed.load(std::memory_order_relaxed)) g_news.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  if (g_armed.load(std::memory_order_relaxed)) g_news.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  if (g_armed.load(std::memory_order_relaxed)) g_news.fetch_add(1, std::memory_order_relaxed);
  return std::malloc(n == 0 ? 1 : n);
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  if (g_armed.load(std::memory_order_relaxed)) g_news.fetch_add(1, std::memory_order_relaxed);
  return std::malloc(n == 0 ? 1 : n);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace forcebot::control {
namespace {

TEST(ControllerAlloc, TheCounterSeesAnAllocation) {
  g_news = 0;
  g_armed = true;
  int* volatile p = new int(3);
  g_armed = false;
  delete p;
  EXPECT_EQ(g_news.load(), 1);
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
  g_news = 0;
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
    g_armed = true;
    r.Tick();  // Tick = fill the input + Step + move the platforms (no allocation in the harness either)
    g_armed = false;
    ++steps;
    for (const FootOutput& f : r.out.foot) {
      if (f.heel_strike) {
        ++strikes;
        next_step_t = r.t + 0.1;
      }
    }
    if (r.out.mode == SupervisorMode::kHeld) ++stops;
  }
  EXPECT_EQ(g_news.load(), 0);
  EXPECT_GE(strikes, 6);  // the loop really walked
  EXPECT_GT(stops, 0);    // and really went through a safe stop
  EXPECT_EQ(r.out.mode, SupervisorMode::kActive);
}

}  // namespace
}  // namespace forcebot::control
