// rinex_to_ubx: a RINEX observation + navigation pair -> a recorded u-blox
// stream (RXM-SFRBX + RXM-RAWX), the input of the ECU firmware and of ubx_replay.
//
// Stream layout, as a receiver would produce it: ports/tools/rinex_ubx_stream.hpp.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "ports/rinex/rinex_nav_reader.hpp"
#include "ports/tools/rinex_ubx_stream.hpp"

namespace {

int usage(const char* msg) {
  if (msg != nullptr) std::fprintf(stderr, "rinex_to_ubx: %s\n", msg);
  std::fprintf(stderr, "usage: rinex_to_ubx <obs> <nav>... --out stream.ubx [--epochs N] [--systems G,E,C,J]\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace skyray;
  std::vector<std::string> positional;
  std::string out_path;
  long max_epochs = -1;
  SystemMask systems = static_cast<SystemMask>(system_bit(GnssSystem::kGps) | system_bit(GnssSystem::kGalileo) |
                                               system_bit(GnssSystem::kBeidou) | system_bit(GnssSystem::kQzss));
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--out" && i + 1 < argc) {
      out_path = argv[++i];
    } else if (a == "--epochs" && i + 1 < argc) {
      char* end = nullptr;
      max_epochs = std::strtol(argv[++i], &end, 10);
      if (end == nullptr || *end != '\0' || max_epochs <= 0) return usage("--epochs takes a positive count");
    } else if (a == "--systems" && i + 1 < argc) {
      systems = 0;
      for (const char* c = argv[++i]; *c != '\0'; ++c) {
        if (*c == ',') continue;
        const GnssSystem s = system_from_letter(*c);
        if (s == GnssSystem::kNone) return usage("--systems takes letters G,E,C,J");
        systems = static_cast<SystemMask>(systems | system_bit(s));
      }
    } else if (!a.empty() && a[0] == '-') {
      return usage(("unknown option " + a).c_str());
    } else {
      positional.push_back(a);
    }
  }
  if (positional.size() < 2 || out_path.empty()) return usage("needs an observation file, a navigation file and --out");

  ports::ParseError err;
  ports::NavData nav;
  for (std::size_t k = 1; k < positional.size(); ++k) {
    if (!ports::read_rinex_nav(positional[k], &nav, &err)) {
      std::fprintf(stderr, "rinex_to_ubx: %s\n", err.to_string().c_str());
      return 2;
    }
  }
  nav.finalize();
  tools::UbxStreamWriter w;
  tools::RinexUbxStats st;
  if (!tools::rinex_to_ubx_stream(positional[0], nav, systems, max_epochs, &w, &st, &err)) {
    std::fprintf(stderr, "rinex_to_ubx: %s\n", err.to_string().c_str());
    return 2;
  }
  std::FILE* f = std::fopen(out_path.c_str(), "wb");
  if (f == nullptr) {
    std::fprintf(stderr, "rinex_to_ubx: %s: cannot write\n", out_path.c_str());
    return 2;
  }
  const auto& b = w.bytes();
  const bool ok = std::fwrite(b.data(), 1, b.size(), f) == b.size();
  if (std::fclose(f) != 0 || !ok) {
    std::fprintf(stderr, "rinex_to_ubx: %s: write failed\n", out_path.c_str());
    return 2;
  }
  std::fprintf(stderr, "rinex_to_ubx: %ld epochs, %d measurements, %d ephemerides (%d unsupported), %d frames, %zu bytes -> %s\n",
               st.epochs, st.measurements, st.ephemerides, st.unsupported, w.frames(), b.size(), out_path.c_str());
  return st.epochs > 0 ? 0 : 2;
}
