// Summary statistics of horizontal errors (mean, std, p95, max) for result tables.
#pragma once
#include <vector>

namespace skyray::ports {

struct ErrorStats {
  int n = 0;
  double mean = 0.0, std = 0.0, p95 = 0.0, max = 0.0, median = 0.0;
};

ErrorStats summarize(std::vector<double> errors);
/// Horizontal distance [m] between two geodetic points (ENU at the first).
double horizontal_error_m(double lat1_deg, double lon1_deg, double h1_m, double lat2_deg, double lon2_deg, double h2_m);

}  // namespace skyray::ports
