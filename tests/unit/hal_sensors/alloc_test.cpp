// Zero-allocation check: operator new (all forms) and, outside sanitizer
// builds, malloc/calloc/realloc are replaced in this binary by counting
// versions. After init, decoding real captures through every decoder of
// this task must not allocate once.
#include <gtest/gtest.h>

#include "hal/pcap/capture_reader.hpp"
#include "hal/pcap/udp_extractor.hpp"
#include "hal/velodyne/data_packet_decoder.hpp"
#include "hal/velodyne/model_detector.hpp"
#include "hal/velodyne/position_packet.hpp"
#include "hal/velodyne/revolution_assembler.hpp"
#include "hal/xsens/mtdata2.hpp"
#include "hal/xsens/xbus_framer.hpp"
#include "tests/common/test_data.hpp"
#include "tests/unit/hal_sensors/sensor_test_io.hpp"

#include "tests/common/alloc_counter.hpp"

using skyray::test::g_alloc_counting;
using skyray::test::g_allocations;

namespace {

using namespace skyray;

TEST(ZeroAllocation, CountingHookWorks) {
  g_allocations = 0;
  g_alloc_counting = true;
  void* volatile p = std::malloc(16);
  int* volatile q = new int(3);
  g_alloc_counting = false;
  std::free(p);
  delete q;
#ifdef SKYRAY_COUNTS_MALLOC
  EXPECT_GE(g_allocations.load(), 2);
#else
  EXPECT_GE(g_allocations.load(), 1);
#endif
}

TEST(ZeroAllocation, DecodingAfterInitDoesNotAllocate) {
  // Init (allowed to allocate: test-side file loading and object setup).
  const auto pcap = test::read_binary(test::shared_data("velodyne-vlp16-decoded-reference/vlp16_from_db3.pcap"));
  const auto small = test::read_binary(test::shared_data("velodyne-pcap-small/hdl32e_lidarutils.pcap"));
  const auto xsens = test::read_binary(test::source_dir() + "/tests/fuzz/corpus/xsens/mti300_golden_all_with_garbage.bin");
  ASSERT_FALSE(pcap.empty());
  ASSERT_FALSE(small.empty());
  ASSERT_FALSE(xsens.empty());
  static hal::CaptureReaderWithBuffer<2048> reader;
  static hal::VelodyneDataPacket pkt;
  static hal::VelodyneRevolutionAssembler<40000> assembler;
  static hal::XbusFramer<512> framer;
  hal::LaserTable t16, t32;
  ASSERT_EQ(hal::build_laser_table(hal::VelodyneModel::kVlp16, hal::default_vlp16_calibration(), t16), Status::kOk);
  ASSERT_EQ(hal::build_laser_table(hal::VelodyneModel::kHdl32e, hal::default_hdl32e_calibration(), t32), Status::kOk);
  hal::VelodyneDataDecoder d16, d32;
  ASSERT_EQ(d16.init(t16, hal::VelodyneDecoderConfig{}), Status::kOk);
  ASSERT_EQ(d32.init(t32, hal::VelodyneDecoderConfig{}), Status::kOk);

  long points = 0, frames = 0, positions = 0, xframes = 0, errors = 0;
  g_allocations = 0;
  g_alloc_counting = true;
  for (const auto* file : {&pcap, &small}) {
    reader.reset();
    hal::VelodyneModelDetector detector;
    const hal::VelodyneDataDecoder& dec = file == &pcap ? d16 : d32;
    std::size_t used = 0;
    while (used < file->size()) {
      hal::CapturedFrame f;
      bool ready = false;
      const std::size_t k = reader.consume(file->data() + used, std::min<std::size_t>(1000, file->size() - used), f, ready);
      used += k;
      if (k == 0 && !ready) break;
      if (!ready) continue;
      hal::UdpDatagram u;
      if (hal::extract_udp_ipv4(f.link_type, f.data, f.captured_length, u) != hal::UdpExtractResult::kOk) continue;
      if (u.dst_port == hal::kVelodyneDataPort) {
        detector.feed(u.payload, u.payload_size);
        if (dec.decode(u.payload, u.payload_size, pkt) != Status::kOk) ++errors;
        points += pkt.num_points;
        if (assembler.add(pkt, static_cast<double>(f.timestamp_ns) * 1e-9)) ++frames;
      } else {
        hal::VelodynePositionPacket pp;
        if (hal::decode_velodyne_position_packet(u.payload, u.payload_size, pp) == Status::kOk) ++positions;
      }
    }
    if (reader.status() != Status::kOk) ++errors;
  }
  std::size_t used = 0;
  while (used < xsens.size()) {
    hal::XbusFrame f;
    bool ready = false;
    used += framer.consume(xsens.data() + used, xsens.size() - used, f, ready);
    if (!ready) continue;
    hal::MtData2 m;
    if (hal::decode_mtdata2(f.data, f.size, m) == Status::kOk) ++xframes;
  }
  g_alloc_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_EQ(errors, 0);
  EXPECT_GT(points, 603 * 80);  // ~14.8k points per 151-packet VLP-16 scan, plus the HDL-32E capture
  EXPECT_GE(frames, 5);
  EXPECT_EQ(positions, 9);
  EXPECT_EQ(xframes, 6);
}

}  // namespace
