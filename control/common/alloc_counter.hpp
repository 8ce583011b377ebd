// Counting allocations in a test binary (the zero-allocation proofs of the 1 kHz step): linking the
// forcebot_alloc_counter library replaces the global operator new / new[] (plain and nothrow) with malloc-backed
// versions that count each call made while the counter is armed, in any thread. Not for production binaries.
//
//   const forcebot::test::AllocationScope counted;   // armed from here ...
//   step();
//   EXPECT_EQ(counted.Count(), 0);                   // ... allocations since the scope began
#pragma once

namespace forcebot::test {

// operator new calls counted so far (only those made while armed), since the process began.
long AllocationCount() noexcept;

// Arming nests: counting is on while there are more Arm() than Disarm() calls.
void ArmAllocationCounter() noexcept;
void DisarmAllocationCounter() noexcept;

// Armed for its lifetime; Count() = allocations since it was made.
class AllocationScope {
 public:
  AllocationScope() noexcept : start_(AllocationCount()) { ArmAllocationCounter(); }
  ~AllocationScope() { DisarmAllocationCounter(); }
  AllocationScope(const AllocationScope&) = delete;
  AllocationScope& operator=(const AllocationScope&) = delete;
  long Count() const noexcept { return AllocationCount() - start_; }

 private:
  long start_;
};

}  // namespace forcebot::test
