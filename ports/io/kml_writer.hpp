// KML track of solutions (Google Earth): one Placemark per valid epoch plus a LineString.
#pragma once
#include <cstdio>
#include <string>
#include <vector>

namespace skyray::ports {

class KmlWriter {
 public:
  bool open(const std::string& path, const std::string& name);
  void add(double lat_deg, double lon_deg, double height_m);
  /// Writes the file; called by the destructor if not called before.
  void close();
  ~KmlWriter() { close(); }

 private:
  std::FILE* f_ = nullptr;
  std::string name_;
  struct P {
    double lat, lon, h;
  };
  std::vector<P> pts_;
};

}  // namespace skyray::ports
