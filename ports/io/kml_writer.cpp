#include "ports/io/kml_writer.hpp"

namespace skyray::ports {
namespace {

std::string xml_escape(const std::string& in) {
  std::string out;
  for (char c : in) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

}  // namespace

bool KmlWriter::open(const std::string& path, const std::string& name) {
  f_ = std::fopen(path.c_str(), "w");
  name_ = name;
  return f_ != nullptr;
}

void KmlWriter::add(double lat_deg, double lon_deg, double height_m) { pts_.push_back({lat_deg, lon_deg, height_m}); }

void KmlWriter::close() {
  if (f_ == nullptr) return;
  std::fprintf(f_, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<kml xmlns=\"http://www.opengis.net/kml/2.2\">\n<Document>\n");
  std::fprintf(f_, "<name>%s</name>\n<Style id=\"p\"><IconStyle><scale>0.4</scale></IconStyle></Style>\n", xml_escape(name_).c_str());
  std::fprintf(f_, "<Placemark><name>track</name><LineString><altitudeMode>absolute</altitudeMode><coordinates>\n");
  for (const P& p : pts_) std::fprintf(f_, "%.9f,%.9f,%.3f\n", p.lon, p.lat, p.h);
  std::fprintf(f_, "</coordinates></LineString></Placemark>\n");
  for (const P& p : pts_)
    std::fprintf(f_, "<Placemark><styleUrl>#p</styleUrl><Point><coordinates>%.9f,%.9f,%.3f</coordinates></Point></Placemark>\n",
                 p.lon, p.lat, p.h);
  std::fprintf(f_, "</Document>\n</kml>\n");
  std::fclose(f_);
  f_ = nullptr;
}

}  // namespace skyray::ports
