// Proves that the simulated rig's Read and Write allocate nothing: this binary links the allocation counter
// (control/common/alloc_counter.hpp), and 3000 closed-loop cycles (a virtual user walking, both feet, noise on) run
// between the counts.
#include <gtest/gtest.h>

#include <string>

#include "control/common/alloc_counter.hpp"
#include "design/sim/sim_rig.hpp"
#include "design/sim/test_fixtures.hpp"

namespace forcebot::sim {
namespace {

TEST(SimRigAlloc, ReadAndWriteAllocateNothing) {
  SimOptions o;
  o.time_scale = 2.8;
  SimRig rig(testing::PaperProfile(), testing::MakeSyntheticGait(testing::SyntheticGait{}), o);
  std::string err;
  ASSERT_TRUE(rig.Start(err));
  runtime::RigReadings r;
  runtime::RigCommands c;
  for (auto& a : c.axis) a = {0.0, true};
  const forcebot::test::AllocationScope counted;  // armed to the end of the test
  for (int k = 0; k < 3000; ++k) {
    const double t = k * 0.001;
    rig.Read(t, r);
    // A crude admittance on the measured force keeps the platforms moving with the user.
    for (int f = 0; f < 2; ++f) {
      c.axis[2 * f].velocity_mps = r.foot[f].force.fx_N / 60.0;
      c.axis[2 * f + 1].velocity_mps = rig.truth().foot[f].stance ? 0.0 : r.foot[f].force.fz_N / 60.0;
    }
    c.t_s = t;
    rig.Write(t, c);
  }
  const long during = counted.Count();
  EXPECT_EQ(during, 0);
  EXPECT_GT(rig.truth().substeps, 29000u);  // it did run the plant
}

}  // namespace
}  // namespace forcebot::sim
