// No heap after init: register_frame (downsampling, de-skew, Gauss-Newton,
// local-map insert and evict) over a drive longer than the map's window.
#include <gtest/gtest.h>

#include "tests/common/alloc_counter.hpp"
#include "tests/unit/registration/registration_harness.hpp"

namespace skyray::test {
namespace {

TEST(RegistrationNoAlloc, RegisterFrameNeverAllocates) {
  const Scene street = structured_street();
  RegistrationHarness h;  // storage allocated here, once
  ASSERT_EQ(h.status, Status::kOk);
  std::vector<Sweep> sweeps;
  for (int k = 0; k < 40; ++k) {  // > 30 frames: eviction runs too
    const Eigen::Matrix3d rot = Eigen::Matrix3d::Identity();
    sweeps.push_back(cast_sweep(street, rot, Eigen::Vector3d(1.0 * k, 0, 2), Eigen::Vector3d(10, 0, 0), 0.0));
  }
  long allocations = -1;
  {
    AllocationScope scope;
    for (int k = 0; k < 40; ++k) {
      RegistrationInput in;
      in.t_s = 1000.0 + 0.1 * k;
      in.points = Span<const LidarPoint>(sweeps[k].points.data(), sweeps[k].points.size());
      in.point_time_s = Span<const float>(sweeps[k].time_s.data(), sweeps[k].time_s.size());
      in.have_attitude = true;
      in.have_rate = true;
      const RegistrationResult r = h.reg.register_frame(in);
      if (r.status != Status::kOk) break;
    }
    allocations = scope.count();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_EQ(h.reg.frames(), 40u);
  EXPECT_EQ(h.reg.local_map().frames(), 30u);
  // The hook itself sees allocations.
  {
    AllocationScope scope;
    std::vector<int>* v = new std::vector<int>(10);
    delete v;
    EXPECT_GE(scope.count(), 1);
  }
}

}  // namespace
}  // namespace skyray::test
