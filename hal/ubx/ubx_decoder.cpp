#include "hal/ubx/ubx_decoder.hpp"

namespace skyray::hal {

UbxDecoder::FrameAdapter::FrameAdapter(UbxDecoder* d) : self(d) {}

UbxDecoder::UbxDecoder(UbxMessageSink* sink) : adapter_(this), framer_(&adapter_), sink_(sink) {}

void UbxDecoder::FrameAdapter::on_ubx_frame(const UbxFrame& f) { self->on_frame(f); }

void UbxDecoder::on_frame(const UbxFrame& f) {
  if (sink_ != nullptr) sink_->on_frame(f);
  if (f.msg_class == ubx_msg::kClassRxm && f.msg_id == ubx_msg::kIdRxmRawx) {
    ++stats_.rawx;
    const Status s = decode_rxm_rawx(f.payload, f.length, &rawx_);
    if (s != Status::kOk) return error(s);
    if (rawx_.week != 0) assembler_.set_reference_week(rawx_.week);
    if (sink_ != nullptr) sink_->on_rawx(rawx_);
    const Status c = converter_.convert(rawx_, &epoch_);
    if (c == Status::kInvalidArgument) return;  // week 0: no time yet, nothing to report
    if (c != Status::kOk) error(c);
    if (sink_ != nullptr) sink_->on_obs_epoch(epoch_);
  } else if (f.msg_class == ubx_msg::kClassRxm && f.msg_id == ubx_msg::kIdRxmSfrbx) {
    ++stats_.sfrbx;
    const Status s = decode_rxm_sfrbx(f.payload, f.length, &sfrbx_);
    if (s != Status::kOk) return error(s);
    if (sink_ != nullptr) sink_->on_sfrbx(sfrbx_);
    // Unsupported signals and broken subframes are counted by the assembler.
    assembler_.add(sfrbx_, &assembled_);
    if (sink_ != nullptr && assembled_.has_ephemeris) sink_->on_ephemeris(assembled_.eph);
    if (sink_ != nullptr && assembled_.has_klobuchar) sink_->on_klobuchar(assembled_.ion_gps);
    if (sink_ != nullptr && assembled_.has_klobuchar_bds) sink_->on_klobuchar_bds(assembled_.ion_bds);
  } else if (f.msg_class == ubx_msg::kClassNav && f.msg_id == ubx_msg::kIdNavPvt) {
    ++stats_.nav_pvt;
    const Status s = decode_nav_pvt(f.payload, f.length, &pvt_);
    if (s != Status::kOk) return error(s);
    if (sink_ != nullptr) sink_->on_nav_pvt(pvt_);
  } else {
    ++stats_.other;
  }
}

}  // namespace skyray::hal
