// Pseudorange error models.
//  - RTKLIB (b34 pntpos varerr): sigma^2 = EFACT^2 * eratio^2 * (a^2 + b^2 / sin el), el >= 5 deg.
//  - goGPS SNR/elevation cofactor, the paper's eq. 12 as corrected in
//    docs/algorithms.md section 2: q = 1/sin^2(el) * 10^(-(S-T)/a) *
//    [(A * 10^((F-T)/a) - 1) (S-T)/(F-T) + 1], weight w = 1/q.
#pragma once
#include "core/gnss/sat_id.hpp"

namespace skyray {

struct RtklibErrorModel {
  double eratio = 100.0;  ///< err[0]: code/phase error ratio
  double a_m = 0.003;     ///< err[1]
  double b_m = 0.003;     ///< err[2]
};

/// Variance [m^2] of the RTKLIB measurement term (without ephemeris/iono/trop terms).
double rtklib_measurement_variance_m2(const RtklibErrorModel& m, double el_rad, GnssSystem sys);

struct GoGpsParams {
  double threshold_dbhz = 50.0;  ///< T: above it the SNR factor is 1
  double floor_dbhz = 10.0;      ///< F: where the SNR factor equals A
  double factor_at_floor = 30.0; ///< A
  double slope_db = 30.0;        ///< a
  bool clamp_above_threshold = false;  ///< goGPS sets q = 1 for S >= T; Wen's code does not
  double sigma0_m = 1.0;         ///< variance = sigma0^2 * q (scale only matters for gates)

  static GoGpsParams paper() { return GoGpsParams{}; }
  /// Wen's R-WLS parameter set (GraphGNSSLib cofactorMatrixCal_R_WLS).
  static GoGpsParams wen_rwls() {
    GoGpsParams p;
    p.threshold_dbhz = 50.0;
    p.factor_at_floor = 30.0;
    p.slope_db = 20.0;
    p.floor_dbhz = 35.0;
    return p;
  }
};

/// goGPS cofactor q (>= 0, larger is worse). el is floored at 5 deg, cn0 <= 0 is taken as F.
double gogps_cofactor(const GoGpsParams& p, double el_rad, double cn0_dbhz);

}  // namespace skyray
