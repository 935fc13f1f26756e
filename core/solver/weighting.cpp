#include "core/solver/weighting.hpp"

#include <cmath>

#include "core/geo/wgs84.hpp"

namespace skyray {
namespace {

constexpr double kMinElevation_rad = 5.0 * kDegToRad;  // RTKLIB MIN_EL

}  // namespace

double rtklib_measurement_variance_m2(const RtklibErrorModel& m, double el_rad, GnssSystem sys) {
  const double fact = sys == GnssSystem::kGlonass ? 1.5 : sys == GnssSystem::kSbas ? 3.0 : 1.0;
  const double el = el_rad < kMinElevation_rad ? kMinElevation_rad : el_rad;
  const double v = m.eratio * m.eratio * (m.a_m * m.a_m + m.b_m * m.b_m / std::sin(el));
  return fact * fact * v;
}

double gogps_cofactor(const GoGpsParams& p, double el_rad, double cn0_dbhz) {
  const double el = el_rad < kMinElevation_rad ? kMinElevation_rad : el_rad;
  const double s = cn0_dbhz > 0.0 ? cn0_dbhz : p.floor_dbhz;
  const double sin_el = std::sin(el);
  const double elev_factor = 1.0 / (sin_el * sin_el);
  if (p.clamp_above_threshold && s >= p.threshold_dbhz) return 1.0;
  const double t = p.threshold_dbhz, f = p.floor_dbhz, a = p.slope_db, big_a = p.factor_at_floor;
  const double snr_factor =
      std::pow(10.0, -(s - t) / a) * ((big_a * std::pow(10.0, (f - t) / a) - 1.0) * (s - t) / (f - t) + 1.0);
  // Wen's unclamped curve keeps falling above T and would turn negative near
  // 152 dB-Hz; keep the cofactor positive so that a hostile C/N0 cannot flip a weight.
  const double q = elev_factor * snr_factor;
  return q > 1e-6 ? q : 1e-6;
}

}  // namespace skyray
