// UBX-NAV-PVT (0x01 0x07): navigation solution, 92-byte payload
// (docs/protocols.md 1.4; u-blox 8 / F9 interface description).
#pragma once
#include <cstddef>
#include <cstdint>

#include "core/common/result.hpp"
#include "core/common/status.hpp"
#include "core/time/gnss_time.hpp"

namespace skyray::hal {

constexpr std::size_t kNavPvtBytes = 92;
/// Firmware before protocol 15 sent 84 bytes (no headVeh/magDec/magAcc).
constexpr std::size_t kNavPvtMinBytes = 84;

enum class PvtFixType : std::uint8_t { kNoFix = 0, kDeadReckoning = 1, k2D = 2, k3D = 3, kGnssDr = 4, kTimeOnly = 5 };

struct NavPvt {
  std::uint32_t itow_ms = 0;
  std::uint16_t year = 0;
  std::uint8_t month = 0, day = 0, hour = 0, minute = 0, second = 0;  ///< UTC
  std::uint8_t valid = 0;      ///< b0 validDate, b1 validTime, b2 fullyResolved, b3 validMag
  std::uint32_t t_acc_ns = 0;
  std::int32_t nano_ns = 0;    ///< fraction of the UTC second, may be negative
  PvtFixType fix_type = PvtFixType::kNoFix;
  std::uint8_t flags = 0;      ///< b0 gnssFixOK, b1 diffSoln, b5 headVehValid, b6-7 carrSoln
  std::uint8_t flags2 = 0;
  std::uint8_t num_sv = 0;
  double lon_deg = 0.0, lat_deg = 0.0;       ///< 1e-7 deg on the wire
  double height_m = 0.0, height_msl_m = 0.0;  ///< ellipsoidal / above MSL
  double h_acc_m = 0.0, v_acc_m = 0.0;
  double vel_n_mps = 0.0, vel_e_mps = 0.0, vel_d_mps = 0.0;
  double ground_speed_mps = 0.0;
  double head_mot_deg = 0.0;
  double s_acc_mps = 0.0;
  double head_acc_deg = 0.0;
  double pdop = 0.0;
  std::uint16_t flags3 = 0;    ///< b0 invalidLlh
  bool has_vehicle_heading = false;  ///< payload was long enough for headVeh/magDec/magAcc
  double head_veh_deg = 0.0;
  double mag_dec_deg = 0.0, mag_acc_deg = 0.0;

  /// Use the fix only when gnssFixOK is set, not just because fixType == 3.
  bool gnss_fix_ok() const { return (flags & 0x01u) != 0; }
  int carrier_solution() const { return (flags >> 6) & 0x03; }
  /// Epoch as GPST from the UTC date/time + nano (leap seconds from core's table).
  /// False unless validDate and validTime are set.
  bool gpst(GnssTime* out) const;
};

/// kMalformed if the payload is shorter than 84 bytes.
Status decode_nav_pvt(const std::uint8_t* payload, std::size_t length, NavPvt* out);
/// Encode a 92-byte payload (values are quantised to the wire units).
Result<std::size_t> encode_nav_pvt(const NavPvt& pvt, std::uint8_t* out, std::size_t capacity);

}  // namespace skyray::hal
