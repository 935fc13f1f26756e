// Carving (SlidingWindowMap::carve_frame, docs/map.md "Beyond the paper (a)")
// against a naive reference: every beam walked voxel by voxel with VoxelDda,
// no brick skipped. carve_beam walks runs of empty bricks at brick scale and
// restarts the traversal only where there is something to carve or mark; that
// must change nothing. Checked beam by beam (each carved as a frame of its own)
// on a street with scattered clutter in the air (occupied bricks with empty
// ones between them): which voxels a beam carved (free_seq) and which column
// tops it marked observed from above (above_free_seq, rule (b)).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <unordered_map>
#include <vector>

#include "core/map/voxel_dda.hpp"
#include "tests/unit/map/map_fixture.hpp"

namespace skyray::test {
namespace {

using Fx = MapFixture<16, 40000, 1 << 17>;

struct Expected {
  std::set<std::uint64_t> carved, marked;
};

/// One beam walked without skipping, with carve_beam's rules, on the grid as it
/// is now: an occupied voxel that still counts is carved; an empty one marks the
/// highest occupied voxel below it within the look-down (unobserved_column_depth,
/// at most 16, and not below the brick under it).
Expected reference_beam(const VoxelGrid& g, const MapParams& p, const Eigen::Vector3d& o, const Eigen::Vector3d& u,
                        double len) {
  Expected e;
  const std::int32_t depth = static_cast<std::int32_t>(std::min<std::uint32_t>(p.unobserved_column_depth, 16));
  VoxelDda dda;
  dda.init(o, u, 0.0, p.voxel_size_m);
  for (; dda.t_m < len; dda.next()) {
    const VoxelKey k = dda.key();
    if (g.voxel_occupied(k)) {
      if (g.effective_count(k) > 0) e.carved.insert(pack_voxel_key(k));
      continue;
    }
    if (!p.unobserved_outcome) continue;
    const std::int32_t d_max = std::min(depth, (k.z & 7) + 8);
    for (std::int32_t z = k.z - 1; z >= k.z - d_max; --z) {
      const VoxelKey below{k.x, k.y, z};
      if (g.voxel_occupied(below)) {
        e.marked.insert(pack_voxel_key(below));
        break;
      }
    }
  }
  return e;
}

/// The slot holding key w (it exists: the reference only names occupied voxels).
const VoxelSlot& slot_of(const VoxelGrid& g, std::uint64_t w) { return *g.find(unpack_voxel_key(w)); }

TEST(CarveReference, SkippingEmptyBricksCarvesAndMarksWhatAVoxelWalkDoes) {
  MapParams p;
  p.carving = false;  // the window is filled without carving; the beams below are carved one by one
  p.carve_ego_volume = false;
  p.transient_removal = false;
  p.carve_beams_per_frame = 1u << 20;  // every beam (no subsampling)
  Fx fx(p);
  ASSERT_EQ(fx.status, Status::kOk);
  const Scene street = street_canyon(3, 9.0, 120.0, 6.0, 30.0);
  // The window saw clutter that has gone when the carving beams are fired:
  // boxes over the road and in the air (occupied bricks with empty ones between
  // them), which the beams cross, carve and pass just above.
  Scene cluttered = street;
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> x(-30.0, 30.0), y(-7.0, 7.0), z(0.0, 14.0);
  for (int i = 0; i < 80; ++i) {
    const Eigen::Vector3d c(x(rng), y(rng), z(rng));
    cluttered.boxes.push_back({c, c + Eigen::Vector3d(0.6, 0.8, 1.5)});
  }
  BeamPattern bp;
  bp.az_step_deg = 0.8;
  for (int i = 0; i < 8; ++i) {
    const InsertReport rep =
        fx.insert(scan(cluttered, Eigen::Vector3d(-20.0 + 5.0 * i, 0.3, 1.9), 0.05 * i, bp, 0.13 * i));
    ASSERT_TRUE(rep.status == Status::kOk || rep.status == Status::kCapacityExceeded);
  }
  // The carving beams: a frame from elsewhere on the street, rotated, so that
  // they cross the window's voxels at other angles; every third return, each
  // carved as a frame of its own (its own seq), so that a mark or carve one
  // beam misses is not hidden by another beam making it.
  const ScanFrame f = scan(street, Eigen::Vector3d(7.3, -1.1, 1.9), 0.7, bp, 0.31);
  const Eigen::Matrix3d r = f.q.normalized().toRotationMatrix();
  const VoxelGrid& g = fx.map.grid();
  std::vector<VoxelSlot> image(g.slots().begin(), g.slots().end());  // the grid as the reference says
  std::unordered_map<std::uint64_t, std::size_t> index;  // carving moves no slot
  for (std::size_t j = 0; j < image.size(); ++j)
    if (image[j].key != kEmptyVoxelWord) index[image[j].key] = j;
  std::size_t carved = 0, marked = 0, beams = 0;
  for (std::size_t i = 0; i < f.points.size(); i += 3) {
    const LidarPoint& lp = f.points[i];
    const Eigen::Vector3d d(lp.x_m, lp.y_m, lp.z_m);
    const double range = d.norm();
    if (!(range > p.min_range_m) || range > p.max_range_m) continue;
    const double len = std::min(range - p.carve_margin_m, p.carve_max_range_m);
    if (len <= 0.0) continue;
    const Expected want = reference_beam(g, p, f.t, r * (d / range), len);
    const auto seq = static_cast<std::uint32_t>(100 + beams);  // newer than the window, hit by no frame
    ScanFrame one;
    one.t = f.t;
    one.q = f.q;
    one.points = {lp};
    fx.map.carve_frame(one.input(), seq, nullptr);
    for (const std::uint64_t w : want.carved) ASSERT_EQ(slot_of(g, w).free_seq, seq) << "beam " << beams;
    for (const std::uint64_t w : want.marked) ASSERT_EQ(slot_of(g, w).above_free_seq, seq) << "beam " << beams;
    for (const std::uint64_t w : want.carved) image[index.at(w)].free_seq = seq;
    for (const std::uint64_t w : want.marked) image[index.at(w)].above_free_seq = seq;
    carved += want.carved.size();
    marked += want.marked.size();
    ++beams;
    if (beams % 64 == 0 || i + 7 >= f.points.size()) {
      // Nothing else changed: every slot as the reference has it.
      for (std::size_t j = 0; j < image.size(); ++j) {
        ASSERT_EQ(g.slots()[j].free_seq, image[j].free_seq) << "slot " << j << " after beam " << beams;
        ASSERT_EQ(g.slots()[j].above_free_seq, image[j].above_free_seq) << "slot " << j << " after beam " << beams;
      }
    }
  }
  // Enough of both happened to mean something.
  EXPECT_GT(beams, 1000u);
  EXPECT_GT(carved, 150u);
  EXPECT_GT(marked, 150u);  // 523 on x86-64, 230 on aarch64 (other scene bits: its libm)
}

}  // namespace
}  // namespace skyray::test
