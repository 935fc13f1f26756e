#include "hal/xsens/mtdata2.hpp"

#include "hal/common/byte_reader.hpp"

namespace skyray::hal {
namespace {

constexpr double kDegToRad = 0.017453292519943295;

// Data identifiers with the format bits cleared (XDI_FullTypeMask 0xFFF0).
constexpr std::uint16_t kXdiTemperature = 0x0810;
constexpr std::uint16_t kXdiUtcTime = 0x1010;
constexpr std::uint16_t kXdiPacketCounter = 0x1020;
constexpr std::uint16_t kXdiSampleTimeFine = 0x1060;
constexpr std::uint16_t kXdiSampleTimeCoarse = 0x1070;
constexpr std::uint16_t kXdiQuaternion = 0x2010;
constexpr std::uint16_t kXdiRotationMatrix = 0x2020;
constexpr std::uint16_t kXdiEulerAngles = 0x2030;
constexpr std::uint16_t kXdiBaroPressure = 0x3010;
constexpr std::uint16_t kXdiDeltaV = 0x4010;
constexpr std::uint16_t kXdiAcceleration = 0x4020;
constexpr std::uint16_t kXdiFreeAcceleration = 0x4030;
constexpr std::uint16_t kXdiRateOfTurn = 0x8020;
constexpr std::uint16_t kXdiDeltaQ = 0x8030;
constexpr std::uint16_t kXdiMagneticField = 0xC020;
constexpr std::uint16_t kXdiStatusByte = 0xE010;
constexpr std::uint16_t kXdiStatusWord = 0xE020;

constexpr std::size_t element_bytes(XsensPrecision p) {
  return p == XsensPrecision::kFp1632 ? 6 : p == XsensPrecision::kFloat64 ? 8 : 4;
}

// One real number in the item's precision (XsMessage_getDataF1220 / FP1632).
double read_real(ByteReader& r, XsensPrecision p) {
  switch (p) {
    case XsensPrecision::kFloat32: return static_cast<double>(r.f32());
    case XsensPrecision::kFp1220: return static_cast<double>(r.i32()) / 1048576.0;  // 2^20
    case XsensPrecision::kFp1632: {
      // 4 bytes of fraction first, then the signed 16-bit integer part.
      const std::uint32_t frac = r.u32();
      const std::int16_t whole = r.i16();
      return static_cast<double>(whole) + static_cast<double>(frac) / 4294967296.0;  // 2^32
    }
    case XsensPrecision::kFloat64: return r.f64();
  }
  return 0.0;
}

// Read n reals scaled by `scale` if the item size matches exactly.
bool read_vector(ByteReader& item, std::size_t item_size, XsensPrecision p, double* dst, std::size_t n, double scale) {
  if (item_size != n * element_bytes(p)) return false;
  for (std::size_t i = 0; i < n; ++i) dst[i] = read_real(item, p) * scale;
  return item.ok();
}

}  // namespace

Status decode_mtdata2(const std::uint8_t* payload, std::size_t size, MtData2& out) {
  out = MtData2{};
  if (payload == nullptr && size != 0) return Status::kInvalidArgument;
  ByteReader r(payload, size, Endian::kBig);
  while (r.remaining() > 0) {
    if (!r.can_read(3)) return Status::kMalformed;
    const std::uint16_t xdi = r.u16();
    const std::size_t item_size = r.u8();
    if (!r.can_read(item_size)) return Status::kMalformed;
    ByteReader item(payload + r.offset(), item_size, Endian::kBig);
    r.skip(item_size);
    const std::uint16_t type = static_cast<std::uint16_t>(xdi & 0xFFF0u);
    const auto precision = static_cast<XsensPrecision>(xdi & 0x0003u);
    const auto frame = static_cast<XsensCoordinates>((xdi >> 2) & 0x0003u);
    bool ok = true;
    std::uint32_t bit = 0;
    switch (type) {
      case kXdiPacketCounter:
        ok = item_size == 2;
        out.packet_counter = item.u16();
        bit = kXsPacketCounter;
        break;
      case kXdiUtcTime:
        ok = item_size == 12;
        out.utc.nanosecond = item.u32();
        out.utc.year = item.u16();
        out.utc.month = item.u8();
        out.utc.day = item.u8();
        out.utc.hour = item.u8();
        out.utc.minute = item.u8();
        out.utc.second = item.u8();
        out.utc.flags = item.u8();
        bit = kXsUtcTime;
        break;
      case kXdiSampleTimeFine:
        ok = item_size == 4;
        out.sample_time_fine = item.u32();
        bit = kXsSampleTimeFine;
        break;
      case kXdiSampleTimeCoarse:
        ok = item_size == 4;
        out.sample_time_coarse_s = item.u32();
        bit = kXsSampleTimeCoarse;
        break;
      case kXdiStatusByte:
        ok = item_size == 1;
        out.status_byte = item.u8();
        bit = kXsStatusByte;
        break;
      case kXdiStatusWord:
        ok = item_size == 4;
        out.status_word = item.u32();
        bit = kXsStatusWord;
        break;
      case kXdiBaroPressure:
        ok = item_size == 4;
        out.baro_pressure_pa = item.u32();
        bit = kXsBaroPressure;
        break;
      case kXdiTemperature:
        ok = read_vector(item, item_size, precision, &out.temperature_degc, 1, 1.0);
        bit = kXsTemperature;
        break;
      case kXdiQuaternion:
        ok = read_vector(item, item_size, precision, out.quaternion, 4, 1.0);
        out.orientation_frame = frame;
        bit = kXsQuaternion;
        break;
      case kXdiRotationMatrix:
        ok = read_vector(item, item_size, precision, out.rotation_matrix, 9, 1.0);
        out.orientation_frame = frame;
        bit = kXsRotationMatrix;
        break;
      case kXdiEulerAngles:
        ok = read_vector(item, item_size, precision, out.euler_rad, 3, kDegToRad);
        out.orientation_frame = frame;
        bit = kXsEulerAngles;
        break;
      case kXdiDeltaV:
        ok = read_vector(item, item_size, precision, out.delta_v_mps, 3, 1.0);
        bit = kXsDeltaV;
        break;
      case kXdiAcceleration:
        ok = read_vector(item, item_size, precision, out.acceleration_mps2, 3, 1.0);
        bit = kXsAcceleration;
        break;
      case kXdiFreeAcceleration:
        ok = read_vector(item, item_size, precision, out.free_acceleration_mps2, 3, 1.0);
        bit = kXsFreeAcceleration;
        break;
      case kXdiRateOfTurn:
        ok = read_vector(item, item_size, precision, out.rate_of_turn_radps, 3, 1.0);
        bit = kXsRateOfTurn;
        break;
      case kXdiDeltaQ:
        ok = read_vector(item, item_size, precision, out.delta_q, 4, 1.0);
        bit = kXsDeltaQ;
        break;
      case kXdiMagneticField:
        ok = read_vector(item, item_size, precision, out.magnetic_field_au, 3, 1.0);
        bit = kXsMagneticField;
        break;
      default:
        ++out.unknown_items;  // skipped by its size, never an error
        break;
    }
    if (!ok || !item.ok()) return Status::kMalformed;
    out.present |= bit;
  }
  return Status::kOk;
}

}  // namespace skyray::hal
