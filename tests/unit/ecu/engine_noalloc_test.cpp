// No heap after init on the firmware's path: with the allocators of this
// binary replaced by counting ones (tests/common/alloc_counter.hpp), the
// GEONET stream goes ISR-style through the UART ring into UbxDecoder and
// UbxPositionEngine; solving 115 epochs must not allocate once.
#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "core/gnss/ephemeris_select.hpp"
#include "hal/app/static_sizes.hpp"
#include "hal/app/ubx_position_engine.hpp"
#include "ports/rinex/rinex_nav_reader.hpp"
#include "ports/rinex/rinex_obs_reader.hpp"
#include "ports/tools/ubx_stream_writer.hpp"
#include "tests/common/alloc_counter.hpp"

namespace skyray::hal {
namespace {

const std::string kRinex = std::string(SKYRAY_SOURCE_DIR) + "/tests/data/rtklib-test-rinex/07590920.05";

std::vector<std::uint8_t> geonet_stream() {
  ports::ParseError err;
  ports::NavData nav;
  EXPECT_TRUE(ports::read_rinex_nav(kRinex + "n", &nav, &err)) << err.to_string();
  nav.finalize();
  ports::RinexObsReader reader;
  EXPECT_TRUE(reader.open(kRinex + "o", &err)) << err.to_string();
  tools::UbxStreamWriter w;
  std::vector<bool> sent(nav.eph.size(), false);
  auto epoch = std::make_unique<ObsEpoch>();
  bool first = true;
  while (reader.next(epoch.get(), &err)) {
    if (first) {
      auto empty = std::make_unique<ObsEpoch>();
      empty->time = add_s(epoch->time, -1.0);
      w.add_rawx(*empty, nav.leap_seconds);
      w.add_gps_klobuchar(nav.ion_gps, epoch->sats[0].sat.prn, epoch->time.tow_s());
      first = false;
    }
    for (int i = 0; i < epoch->n; ++i) {
      const int k = select_kepler(nav.view(), epoch->sats[i].sat, epoch->time, false);
      if (k >= 0 && !sent[static_cast<std::size_t>(k)]) {
        sent[static_cast<std::size_t>(k)] = true;
        w.add_ephemeris(nav.eph[static_cast<std::size_t>(k)]);
      }
    }
    w.add_rawx(*epoch, nav.leap_seconds);
  }
  return w.bytes();
}

struct CountOutput final : PositionOutput {
  int ok = 0;
  void on_position(const PositionReport& r) override { ok += r.status == Status::kOk; }
};

TEST(EcuNoAlloc, RingDecoderEngineDoNotAllocate) {
  const std::vector<std::uint8_t> stream = geonet_stream();
  ASSERT_GT(stream.size(), 30000u);
  static CountOutput out;
  static UbxPositionEngine engine(PositionEngineConfig{}, &out);
  static UbxDecoder decoder(engine.sink());
  static FirmwareUartRing ring;
  long allocations = -1;
  {
    test::AllocationScope scope;
    std::uint8_t work[256];
    for (std::size_t i = 0, step = 1; i < stream.size(); i += step, step = step % 61 + 1) {
      ring.push(stream.data() + i, std::min(step, stream.size() - i));
      std::size_t k = 0;
      while ((k = ring.pop(work, sizeof work)) > 0) decoder.feed(work, k);
    }
    decoder.flush();
    allocations = scope.count();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_EQ(out.ok, 115);  // RTKLIB solves 115 of the 120 epochs (tests/data PROVENANCE.md)
  EXPECT_EQ(ring.overrun_bytes(), 0u);
}

}  // namespace
}  // namespace skyray::hal
