#include "ports/io/error_stats.hpp"

#include <algorithm>
#include <cmath>

#include "core/geo/wgs84.hpp"

namespace skyray::ports {

ErrorStats summarize(std::vector<double> e) {
  ErrorStats s;
  s.n = static_cast<int>(e.size());
  if (e.empty()) return s;
  double sum = 0.0;
  for (double v : e) sum += v;
  s.mean = sum / static_cast<double>(e.size());
  double ss = 0.0;
  for (double v : e) ss += (v - s.mean) * (v - s.mean);
  s.std = e.size() > 1 ? std::sqrt(ss / static_cast<double>(e.size() - 1)) : 0.0;
  std::sort(e.begin(), e.end());
  s.max = e.back();
  // Nearest-rank percentiles.
  const auto rank = [&](double p) {
    std::size_t k = static_cast<std::size_t>(std::ceil(p * static_cast<double>(e.size())));
    if (k < 1) k = 1;
    return e[k - 1];
  };
  s.p95 = rank(0.95);
  s.median = rank(0.5);
  return s;
}

double horizontal_error_m(double lat1, double lon1, double h1, double lat2, double lon2, double h2) {
  const Geodetic a{lat1 * kDegToRad, lon1 * kDegToRad, h1};
  const Geodetic b{lat2 * kDegToRad, lon2 * kDegToRad, h2};
  const Eigen::Vector3d enu = ecef_to_enu(geodetic_to_ecef(b), a);
  return std::hypot(enu.x(), enu.y());
}

}  // namespace skyray::ports
