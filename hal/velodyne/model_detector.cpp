#include "hal/velodyne/model_detector.hpp"

#include "hal/velodyne/data_packet_decoder.hpp"
#include "hal/velodyne/firing_timing.hpp"

namespace skyray::hal {
namespace {

constexpr std::uint32_t kMicrosecondsPerHour = 3600u * 1000000u;
constexpr double kTolerance = 0.15;

bool near(double value, double expected) { return value > expected * (1.0 - kTolerance) && value < expected * (1.0 + kTolerance); }

// Spin rate implied by the median block-to-block azimuth step, in Hz.
double spin_rate_hz(const VelodyneBlockHeaders& h, VelodyneModel model, bool dual) {
  const std::size_t stride = dual ? 2 : 1;
  std::uint32_t steps = 0;
  std::uint32_t sum = 0;
  for (std::size_t b = 0; b + stride < kVelodyneBlocksPerPacket; b += stride) {
    const std::uint32_t s = (36000u + h.azimuth_cdeg[b + stride] - h.azimuth_cdeg[b]) % 36000u;
    if (s > 0 && s < 1000) {
      sum += s;
      ++steps;
    }
  }
  if (steps == 0) return 0.0;
  const double deg_per_block = static_cast<double>(sum) / steps / 100.0;
  return deg_per_block / 360.0 / (block_duration_us(model) * 1e-6);
}

}  // namespace

VelodyneModel VelodyneModelDetector::feed(const std::uint8_t* payload, std::size_t size) {
  VelodyneBlockHeaders h;
  if (!read_velodyne_block_headers(payload, size, h)) return model_;
  const std::uint8_t mode = static_cast<std::uint8_t>(h.return_mode);
  if (model_ != VelodyneModel::kUnknown) {
    const std::uint8_t expected = model_ == VelodyneModel::kVlp16 ? kVelodyneProductIdVlp16 : kVelodyneProductIdHdl32e;
    if (h.product_id != expected) ++product_id_mismatches_;
    return model_;
  }
  if (h.return_mode != VelodyneReturnMode::kUnknown && have_previous_ && mode == previous_return_mode_) {
    const std::uint32_t step_us =
        (kMicrosecondsPerHour + h.timestamp_us_of_hour - previous_timestamp_us_) % kMicrosecondsPerHour;
    const bool dual = h.return_mode == VelodyneReturnMode::kDual;
    const double blocks = dual ? 6.0 : 12.0;
    const double step = static_cast<double>(step_us);
    const bool vlp16 = near(step, blocks * kVlp16BlockUs);
    const bool hdl32e = near(step, blocks * kHdl32eBlockUs);
    VelodyneModel guess = VelodyneModel::kUnknown;
    if (vlp16 && !hdl32e) guess = VelodyneModel::kVlp16;
    if (hdl32e && !vlp16) guess = VelodyneModel::kHdl32e;
    if (guess != VelodyneModel::kUnknown) {
      const double hz = spin_rate_hz(h, guess, dual);
      if (hz >= 4.5 && hz <= 21.0) {
        model_ = guess;
        const std::uint8_t expected = model_ == VelodyneModel::kVlp16 ? kVelodyneProductIdVlp16 : kVelodyneProductIdHdl32e;
        if (h.product_id != expected) ++product_id_mismatches_;
      }
    }
  }
  have_previous_ = true;
  previous_timestamp_us_ = h.timestamp_us_of_hour;
  previous_return_mode_ = mode;
  return model_;
}

}  // namespace skyray::hal
