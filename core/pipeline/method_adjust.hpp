// The four positioning methods of the paper's evaluation, all from one
// classification pass (docs/algorithms.md section 2):
//   wls     goGPS weights, every satellite;
//   wls-ne  NLOS satellites excluded;
//   r-wls   every NLOS satellite's weight x K_w (eq. 11);
//   cr-wls  NLOS with a reflector corrected by the delay (eq. 6, normal weight),
//           the other NLOS de-weighted by K_w.
#pragma once
#include <cstdint>

#include "core/pipeline/sat_class.hpp"
#include "core/solver/spp_solver.hpp"

namespace skyray {

enum class Method : std::uint8_t { kWls = 0, kWlsNe = 1, kRWls = 2, kCrWls = 3 };
constexpr int kNumMethods = 4;

constexpr const char* method_name(Method m) {
  switch (m) {
    case Method::kWls: return "wls";
    case Method::kWlsNe: return "wls-ne";
    case Method::kRWls: return "r-wls";
    case Method::kCrWls: return "cr-wls";
  }
  return "?";
}

/// The solver adjustment of one measurement under a method.
MeasurementAdjust method_adjust(Method m, SatClass cls, double delay_m, double k_w, double corrected_scale = 1.0);

}  // namespace skyray
