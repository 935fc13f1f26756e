#include "core/pipeline/method_adjust.hpp"

namespace skyray {

MeasurementAdjust method_adjust(Method m, SatClass cls, double delay_m, double k_w, double corrected_scale) {
  MeasurementAdjust a;
  if (!is_nlos(cls)) return a;
  switch (m) {
    case Method::kWls: break;
    case Method::kWlsNe: a.exclude = true; break;
    case Method::kRWls: a.weight_scale = k_w; break;
    case Method::kCrWls:
      if (cls == SatClass::kNlosCorrected) {
        a.delay_m = delay_m;
        a.weight_scale = corrected_scale;
      } else {
        a.weight_scale = k_w;
      }
      break;
  }
  return a;
}

}  // namespace skyray
