// Proves that the solve loop performs no heap allocation after initialisation
// (tests/common/alloc_counter.hpp replaces the allocators in this binary).
#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "core/solver/spp_solver.hpp"
#include "ports/rinex/rinex_nav_reader.hpp"
#include "ports/rinex/rinex_obs_reader.hpp"
#include "tests/common/alloc_counter.hpp"
#include "tests/common/test_data.hpp"

namespace skyray {
namespace {

TEST(SppNoMalloc, SolveLoopAllocatesNothing) {
  ports::ParseError err;
  ports::NavData nav;
  ASSERT_TRUE(ports::read_rinex_nav(test::bundled_data("rtklib-test-rinex/07590920.05n"), &nav, &err));
  nav.finalize();
  ports::RinexObsReader reader;
  ASSERT_TRUE(reader.open(test::bundled_data("rtklib-test-rinex/07590920.05o"), &err));
  std::vector<ObsEpoch> epochs;
  auto ep = std::make_unique<ObsEpoch>();
  while (reader.next(ep.get(), &err)) epochs.push_back(*ep);
  ASSERT_EQ(epochs.size(), 120u);
  const NavView view = nav.view();
  auto sol = std::make_unique<SppSolution>();
  for (WeightingMode w : {WeightingMode::kRtklib, WeightingMode::kGoGps}) {
    SppOptions o;
    o.weighting = w;
    o.fde_max_exclusions = 3;
    SppSolver solver(o);
    int ok = 0;
    long allocations = 0;
    {
      test::AllocationScope scope;
      for (const ObsEpoch& e : epochs) ok += solver.solve(e, view, {}, sol.get()) == Status::kOk ? 1 : 0;
      allocations = scope.count();
    }
    EXPECT_EQ(allocations, 0) << "heap allocations inside SppSolver::solve";
    EXPECT_GT(ok, 100);
  }
  // The counter itself works (guards against a hook that never fires).
  long probe_count = 0;
  {
    test::AllocationScope scope;
    auto* probe = new std::vector<int>(100);
    probe_count = scope.count();
    delete probe;
  }
  EXPECT_GT(probe_count, 0);
}

}  // namespace
}  // namespace skyray
