// The four methods' adjustment table (docs/algorithms.md section 2), written out by hand.
#include <gtest/gtest.h>

#include "core/pipeline/method_adjust.hpp"

namespace skyray {
namespace {

TEST(MethodAdjust, LosIsNeverTouched) {
  for (int m = 0; m < kNumMethods; ++m)
    for (SatClass c : {SatClass::kLos, SatClass::kLosDefault}) {
      const MeasurementAdjust a = method_adjust(static_cast<Method>(m), c, 12.0, 0.75);
      EXPECT_EQ(a.delay_m, 0.0);
      EXPECT_EQ(a.weight_scale, 1.0);
      EXPECT_FALSE(a.exclude);
    }
}

TEST(MethodAdjust, NlosPerMethod) {
  // wls: untouched.
  EXPECT_EQ(method_adjust(Method::kWls, SatClass::kNlosCorrected, 12.0, 0.75).delay_m, 0.0);
  EXPECT_EQ(method_adjust(Method::kWls, SatClass::kNlosDeweighted, 0.0, 0.75).weight_scale, 1.0);
  // wls-ne: excluded, corrected or not.
  EXPECT_TRUE(method_adjust(Method::kWlsNe, SatClass::kNlosCorrected, 12.0, 0.75).exclude);
  EXPECT_TRUE(method_adjust(Method::kWlsNe, SatClass::kNlosDeweighted, 0.0, 0.75).exclude);
  // r-wls: K_w for every NLOS, no correction.
  const MeasurementAdjust r = method_adjust(Method::kRWls, SatClass::kNlosCorrected, 12.0, 0.75);
  EXPECT_EQ(r.weight_scale, 0.75);
  EXPECT_EQ(r.delay_m, 0.0);
  // cr-wls: corrected at normal weight, else K_w.
  const MeasurementAdjust c = method_adjust(Method::kCrWls, SatClass::kNlosCorrected, 12.0, 0.75);
  EXPECT_EQ(c.delay_m, 12.0);
  EXPECT_EQ(c.weight_scale, 1.0);
  const MeasurementAdjust d = method_adjust(Method::kCrWls, SatClass::kNlosDeweighted, 0.0, 0.5);
  EXPECT_EQ(d.weight_scale, 0.5);
  EXPECT_FALSE(d.exclude);
  // A correction from an extended wall (map (d)) carries its own weight scale, in cr-wls only.
  const MeasurementAdjust e = method_adjust(Method::kCrWls, SatClass::kNlosCorrected, 12.0, 0.5, 0.1);
  EXPECT_EQ(e.delay_m, 12.0);
  EXPECT_EQ(e.weight_scale, 0.1);
  EXPECT_EQ(method_adjust(Method::kCrWls, SatClass::kNlosDeweighted, 0.0, 0.5, 0.1).weight_scale, 0.5);
  EXPECT_EQ(method_adjust(Method::kRWls, SatClass::kNlosCorrected, 12.0, 0.5, 0.1).weight_scale, 0.5);
  EXPECT_EQ(method_adjust(Method::kWls, SatClass::kNlosCorrected, 12.0, 0.5, 0.1).weight_scale, 1.0);
}

TEST(MethodAdjust, Names) {
  EXPECT_STREQ(method_name(Method::kCrWls), "cr-wls");
  EXPECT_STREQ(sat_class_name(SatClass::kNlosCorrected), "NLOS_CORRECTED");
  EXPECT_STREQ(sat_class_name(SatClass::kLosDefault), "LOS_DEFAULT");
}

}  // namespace
}  // namespace skyray
