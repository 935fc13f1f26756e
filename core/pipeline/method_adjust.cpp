#include "core/pipeline/method_adjust.hpp"

namespace skyray {

MeasurementAdjust method_adjust(Method m, SatClass cls, double delay_m, double k_w) {
  MeasurementAdjust a;
  if (!is_nlos(cls)) return a;
  switch (m) {
    case Method::kWls: break;
    case Method::kWlsNe: a.exclude = true; break;
    case Method::kRWls: a.weight_scale = k_w; break;
    case Method::kCrWls:
      if (cls == SatClass::kNlosCorrected) a.delay_m = delay_m;
      else a.weight_scale = k_w;
      break;
  }
  return a;
}

}  // namespace skyray
