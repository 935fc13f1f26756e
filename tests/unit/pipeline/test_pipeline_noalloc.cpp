// No heap after init in core/pipeline: 120 real epochs (RTKLIB's bundled
// 07590920.05o/n, a static receiver) through insert_frame + process_epoch with
// a synthetic street of two walls around the odometry origin, so that rays
// march, reflector searches run and all four methods are solved.
#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "core/map/map_storage.hpp"
#include "core/pipeline/nlos_pipeline.hpp"
#include "ports/rinex/rinex_nav_reader.hpp"
#include "ports/rinex/rinex_obs_reader.hpp"
#include "tests/common/alloc_counter.hpp"
#include "tests/common/test_data.hpp"

namespace skyray {
namespace {

using Storage = StaticMapStorage<4, 60000, 1u << 17>;

TEST(PipelineNoAlloc, EpochLoopAllocatesNothing) {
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

  const double t0 = epochs.front().time.to_seconds();
  std::vector<TimedPose> odo(2), att(2);
  odo[0].t_s = att[0].t_s = t0 - 1.0;
  odo[1].t_s = att[1].t_s = t0 + 200.0;
  // A north-south street, walls at x = +-8 m, 3 m tall on the east, 25 m on the west.
  std::vector<LidarPoint> pts;
  for (double y = -30.0; y <= 30.0; y += 0.25) {
    for (double z = -1.5; z <= 3.0; z += 0.25) pts.push_back({8.0f, static_cast<float>(y), static_cast<float>(z)});
    for (double z = -1.5; z <= 25.0; z += 0.25) pts.push_back({-8.0f, static_cast<float>(y), static_cast<float>(z)});
  }
  auto storage = std::make_unique<Storage>();
  auto pipeline = std::make_unique<NlosPipeline>();
  auto out = std::make_unique<EpochOutput>();
  PipelineSensors sensors;
  sensors.odometry = Span<const TimedPose>(odo.data(), odo.size());
  sensors.attitude = Span<const TimedPose>(att.data(), att.size());
  for (PipelineParams params : {PipelineParams::skyray_mode(), PipelineParams::paper_mode()}) {
    // One frame per 40 epochs and a two-sample constant track: neither is a
    // fault here (docs/pipeline.md "Faults"), so every epoch marches rays.
    params.max_map_age_s = 1e3;
    params.max_extrapolation_s = 1e3;
    ASSERT_EQ(pipeline->init(params, storage->view(), sensors), Status::kOk);
    long allocations = 0;
    int solved = 0;
    long long nlos = 0;
    {
      test::AllocationScope scope;
      for (std::size_t k = 0; k < epochs.size(); ++k) {
        if (k % 40 == 0) pipeline->insert_frame(epochs[k].time.to_seconds(), Span<const LidarPoint>(pts.data(), pts.size()));
        pipeline->process_epoch(epochs[k], view, Span<const OracleLabel>(), out.get());
        solved += out->sol[static_cast<int>(Method::kCrWls)].status == Status::kOk ? 1 : 0;
        nlos += out->n_nlos;
      }
      allocations = scope.count();
    }
    EXPECT_EQ(allocations, 0) << "heap allocations inside the pipeline's epoch loop";
    EXPECT_GT(solved, 100);
    EXPECT_GT(nlos, 0);  // the walls block something: the march/reflector path really ran
  }
}

}  // namespace
}  // namespace skyray
