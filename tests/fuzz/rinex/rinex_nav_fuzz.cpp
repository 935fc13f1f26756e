// Fuzz target: RINEX navigation reader on arbitrary text, then orbit evaluation
// of whatever it accepted (the decoded values must not break the core models).
#include <cstdint>
#include <cstdlib>
#include <string>

#include "core/gnss/glonass_orbit.hpp"
#include "core/gnss/kepler_orbit.hpp"
#include "ports/rinex/rinex_nav_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  skyray::ports::NavData nav;
  skyray::ports::ParseError err;
  if (!skyray::ports::parse_rinex_nav(text, "fuzz.nav", &nav, &err)) {
    if (!err.set || err.message.empty()) std::abort();
    return 0;
  }
  nav.finalize();
  for (const auto& e : nav.eph) (void)skyray::kepler_position(skyray::add_s(e.toe, 100.0), e);
  for (const auto& g : nav.geph) (void)skyray::glonass_position(skyray::add_s(g.toe, 100.0), g);
  return 0;
}
