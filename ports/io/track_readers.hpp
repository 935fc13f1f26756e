// Readers for position tracks used as references: ground-truth CSV files and
// RTKLIB .pos solutions (llh, GPST week/TOW).
#pragma once
#include <string>
#include <vector>

#include "core/time/gnss_time.hpp"
#include "ports/common/parse_error.hpp"

namespace skyray::ports {

struct TrackPoint {
  double t_s = 0.0;  ///< GPST seconds since 1980-01-06
  double lat_deg = 0.0, lon_deg = 0.0, height_m = 0.0;
};

/// Ground truth: the dataset format `t,lat_deg,lon_deg,height_m` (with header), or the
/// UrbanNav CSV `gps_week,gps_tow,lat,lon,h` / `tow,tow,lat,lon,h` (no header; a week
/// below 5000 is a week number, otherwise `week_hint` gives the week).
bool read_truth_csv(const std::string& path, int week_hint, std::vector<TrackPoint>* out, ParseError* err);
/// RTKLIB .pos with `out-solformat=llh` and `out-timeform=tow` (week TOW lat lon h Q ns ...).
bool read_rtklib_pos(const std::string& path, std::vector<TrackPoint>* out, std::vector<int>* q, ParseError* err);
/// Nearest point within tol_s of t, or nullptr. Track must be sorted by time.
const TrackPoint* nearest(const std::vector<TrackPoint>& track, double t_s, double tol_s);

}  // namespace skyray::ports
