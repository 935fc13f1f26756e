// Which sensor sent a data packet. Byte 1205 (product id) is NOT trusted on
// its own: the VLP-16 capture in velodyne-pcap-small carries HDL-32E's 0x21.
//
// Rule (docs/hal-sensors.md): a configured model always wins. Otherwise the
// model is inferred from timing structure: a packet spans 12 firing blocks
// (6 in dual mode) of 110.592 us on a VLP-16 and 46.080 us on an HDL-32E
// (protocols.md 2.3), so the timestamp step between consecutive packets is
// ~1327 / ~553 us (single) or ~664 / ~276 us (dual). The detector needs two
// consecutive packets with the same return mode; a step within 15 % of one
// model's span, and not of the other's, decides. The rotation rate this
// implies (block azimuth step / block duration) must also be 5..20 Hz, the
// spin range of both sensors. The product id is only reported.
#pragma once
#include <cstddef>
#include <cstdint>

#include "hal/velodyne/velodyne_types.hpp"

namespace skyray::hal {

class VelodyneModelDetector {
 public:
  /// configured != kUnknown fixes the model (no inference).
  explicit VelodyneModelDetector(VelodyneModel configured = VelodyneModel::kUnknown) : model_(configured) {}

  /// Feed a UDP payload of port 2368; returns the model once known.
  VelodyneModel feed(const std::uint8_t* payload, std::size_t size);
  VelodyneModel model() const { return model_; }
  /// Number of packets whose product id disagreed with the decided model.
  std::uint32_t product_id_mismatches() const { return product_id_mismatches_; }

 private:
  VelodyneModel model_;
  bool have_previous_ = false;
  std::uint32_t previous_timestamp_us_ = 0;
  std::uint8_t previous_return_mode_ = 0;
  std::uint32_t product_id_mismatches_ = 0;
};

}  // namespace skyray::hal
