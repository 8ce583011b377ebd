// The allocation counter itself: every form of operator new is counted while armed and none while disarmed, arming
// nests, other threads' allocations count, and what it hands out is usable memory with the alignment asked for.
#include "control/common/alloc_counter.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <memory>
#include <new>
#include <thread>
#include <vector>

namespace forcebot::test {
namespace {

struct alignas(64) Wide {
  double v[8];
};

TEST(AllocCounter, CountsEveryFormOfNewWhileArmed) {
  const AllocationScope counted;
  int* volatile a = new int(3);
  int* volatile b = new int[5];
  int* volatile c = new (std::nothrow) int(4);
  Wide* volatile d = new Wide{};
  EXPECT_EQ(counted.Count(), 4);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(static_cast<Wide*>(d)) % alignof(Wide), 0u);
  EXPECT_EQ(*a + *c, 7);
  delete a;
  delete[] b;
  delete c;
  delete d;
  EXPECT_EQ(counted.Count(), 4);  // freeing is not counted
}

TEST(AllocCounter, NothingCountsWhileDisarmedAndArmingNests) {
  const long before = AllocationCount();
  auto p = std::make_unique<std::vector<int>>(100);
  EXPECT_EQ(AllocationCount(), before);
  {
    const AllocationScope outer;
    {
      const AllocationScope inner;
    }
    p->resize(1000);  // still armed: the outer scope holds
    EXPECT_EQ(outer.Count(), 1);
  }
  p->resize(10000);
  EXPECT_EQ(AllocationCount(), before + 1);
}

TEST(AllocCounter, AllocationsInOtherThreadsCount) {
  const AllocationScope counted;
  const long before = counted.Count();
  long in_thread = 0;
  std::thread t([&] {  // the std::thread's own state is allocated in this thread, before it starts
    const long start = AllocationCount();
    int* volatile p = new int(1);
    in_thread = AllocationCount() - start;
    delete p;
  });
  t.join();
  EXPECT_EQ(in_thread, 1);
  EXPECT_GE(counted.Count() - before, 2);
}

}  // namespace
}  // namespace forcebot::test
