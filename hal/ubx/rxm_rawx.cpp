#include "hal/ubx/rxm_rawx.hpp"

#include "hal/common/byte_reader.hpp"
#include "hal/ubx/ubx_writer.hpp"

namespace skyray::hal {

Status decode_rxm_rawx(const std::uint8_t* payload, std::size_t length, RawxMessage* out) {
  if (out == nullptr || (payload == nullptr && length > 0)) return Status::kInvalidArgument;
  if (length < kRawxHeaderBytes) return Status::kMalformed;
  ByteReader r(payload, length, Endian::kLittle);
  out->rcv_tow_s = r.f64();
  out->week = r.u16();
  out->leap_s = r.i8();
  out->num_meas = r.u8();
  out->rec_stat = r.u8();
  out->version = r.u8();
  r.skip(2);
  if (length < kRawxHeaderBytes + kRawxMeasBytes * out->num_meas) {
    out->num_meas = 0;
    return Status::kMalformed;
  }
  for (int i = 0; i < out->num_meas; ++i) {
    RawxMeas& m = out->meas[i];
    r.seek(kRawxHeaderBytes + kRawxMeasBytes * static_cast<std::size_t>(i));
    m.pr_m = r.f64();
    m.cp_cyc = r.f64();
    m.dop_hz = r.f32();
    m.gnss_id = r.u8();
    m.sv_id = r.u8();
    m.sig_id = r.u8();
    m.freq_id = r.u8();
    m.locktime_ms = r.u16();
    m.cno_dbhz = r.u8();
    m.pr_stdev = r.u8();
    m.cp_stdev = r.u8();
    m.do_stdev = r.u8();
    m.trk_stat = r.u8();
  }
  return r.ok() ? Status::kOk : Status::kMalformed;
}

Result<std::size_t> encode_rxm_rawx(const RawxMessage& msg, std::uint8_t* out, std::size_t capacity) {
  ByteWriter w(out, capacity);
  w.f64(msg.rcv_tow_s);
  w.u16(msg.week);
  w.i8(msg.leap_s);
  w.u8(msg.num_meas);
  w.u8(msg.rec_stat);
  w.u8(msg.version);
  w.zeros(2);
  for (int i = 0; i < msg.num_meas; ++i) {
    const RawxMeas& m = msg.meas[i];
    w.f64(m.pr_m);
    w.f64(m.cp_cyc);
    w.f32(m.dop_hz);
    w.u8(m.gnss_id);
    w.u8(m.sv_id);
    w.u8(m.sig_id);
    w.u8(m.freq_id);
    w.u16(m.locktime_ms);
    w.u8(m.cno_dbhz);
    w.u8(m.pr_stdev);
    w.u8(m.cp_stdev);
    w.u8(m.do_stdev);
    w.u8(m.trk_stat);
    w.u8(0);
  }
  if (!w.ok()) return Status::kCapacityExceeded;
  return w.size();
}

}  // namespace skyray::hal
