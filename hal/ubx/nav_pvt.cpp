#include "hal/ubx/nav_pvt.hpp"

#include <cmath>

#include "hal/common/byte_reader.hpp"
#include "hal/ubx/ubx_writer.hpp"

namespace skyray::hal {
namespace {
std::int32_t q_i32(double v, double unit) { return static_cast<std::int32_t>(std::lround(v / unit)); }
std::uint32_t q_u32(double v, double unit) { return static_cast<std::uint32_t>(std::lround(v / unit)); }
}  // namespace

bool NavPvt::gpst(GnssTime* out) const {
  if (out == nullptr || (valid & 0x03u) != 0x03u) return false;
  const GnssTime utc = from_calendar(year, month, day, hour, minute, static_cast<double>(second) + nano_ns * 1e-9);
  *out = utc_to_gpst(utc);
  return true;
}

Status decode_nav_pvt(const std::uint8_t* payload, std::size_t length, NavPvt* out) {
  if (out == nullptr || (payload == nullptr && length > 0)) return Status::kInvalidArgument;
  if (length < kNavPvtMinBytes) return Status::kMalformed;
  ByteReader r(payload, length, Endian::kLittle);
  NavPvt p;
  p.itow_ms = r.u32();
  p.year = r.u16();
  p.month = r.u8();
  p.day = r.u8();
  p.hour = r.u8();
  p.minute = r.u8();
  p.second = r.u8();
  p.valid = r.u8();
  p.t_acc_ns = r.u32();
  p.nano_ns = r.i32();
  const std::uint8_t fix = r.u8();
  p.fix_type = fix <= 5 ? static_cast<PvtFixType>(fix) : PvtFixType::kNoFix;
  p.flags = r.u8();
  p.flags2 = r.u8();
  p.num_sv = r.u8();
  p.lon_deg = r.i32() * 1e-7;
  p.lat_deg = r.i32() * 1e-7;
  p.height_m = r.i32() * 1e-3;
  p.height_msl_m = r.i32() * 1e-3;
  p.h_acc_m = r.u32() * 1e-3;
  p.v_acc_m = r.u32() * 1e-3;
  p.vel_n_mps = r.i32() * 1e-3;
  p.vel_e_mps = r.i32() * 1e-3;
  p.vel_d_mps = r.i32() * 1e-3;
  p.ground_speed_mps = r.i32() * 1e-3;
  p.head_mot_deg = r.i32() * 1e-5;
  p.s_acc_mps = r.u32() * 1e-3;
  p.head_acc_deg = r.u32() * 1e-5;
  p.pdop = r.u16() * 0.01;
  p.flags3 = r.u16();
  r.skip(4);
  if (length >= kNavPvtBytes) {
    p.has_vehicle_heading = true;
    p.head_veh_deg = r.i32() * 1e-5;
    p.mag_dec_deg = r.i16() * 1e-2;
    p.mag_acc_deg = r.u16() * 1e-2;
  }
  if (!r.ok()) return Status::kMalformed;
  if (fix > 5) return Status::kMalformed;
  *out = p;
  return Status::kOk;
}

Result<std::size_t> encode_nav_pvt(const NavPvt& p, std::uint8_t* out, std::size_t capacity) {
  ByteWriter w(out, capacity);
  w.u32(p.itow_ms);
  w.u16(p.year);
  w.u8(p.month);
  w.u8(p.day);
  w.u8(p.hour);
  w.u8(p.minute);
  w.u8(p.second);
  w.u8(p.valid);
  w.u32(p.t_acc_ns);
  w.i32(p.nano_ns);
  w.u8(static_cast<std::uint8_t>(p.fix_type));
  w.u8(p.flags);
  w.u8(p.flags2);
  w.u8(p.num_sv);
  w.i32(q_i32(p.lon_deg, 1e-7));
  w.i32(q_i32(p.lat_deg, 1e-7));
  w.i32(q_i32(p.height_m, 1e-3));
  w.i32(q_i32(p.height_msl_m, 1e-3));
  w.u32(q_u32(p.h_acc_m, 1e-3));
  w.u32(q_u32(p.v_acc_m, 1e-3));
  w.i32(q_i32(p.vel_n_mps, 1e-3));
  w.i32(q_i32(p.vel_e_mps, 1e-3));
  w.i32(q_i32(p.vel_d_mps, 1e-3));
  w.i32(q_i32(p.ground_speed_mps, 1e-3));
  w.i32(q_i32(p.head_mot_deg, 1e-5));
  w.u32(q_u32(p.s_acc_mps, 1e-3));
  w.u32(q_u32(p.head_acc_deg, 1e-5));
  w.u16(static_cast<std::uint16_t>(std::lround(p.pdop / 0.01)));
  w.u16(p.flags3);
  w.zeros(4);
  w.i32(q_i32(p.head_veh_deg, 1e-5));
  w.i16(static_cast<std::int16_t>(std::lround(p.mag_dec_deg / 1e-2)));
  w.u16(static_cast<std::uint16_t>(std::lround(p.mag_acc_deg / 1e-2)));
  if (!w.ok()) return Status::kCapacityExceeded;
  return w.size();
}

}  // namespace skyray::hal
