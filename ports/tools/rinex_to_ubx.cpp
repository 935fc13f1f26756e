// rinex_to_ubx: a RINEX observation + navigation pair -> a recorded u-blox
// stream (RXM-SFRBX + RXM-RAWX), the input of the ECU firmware and of ubx_replay.
//
// Stream layout, as a receiver would produce it:
//  1. one RAWX with no measurements 1 s before the first epoch (the receiver
//     knows the time before it tracks anything); it gives the decoder the GPS
//     week that resolves the 10-bit LNAV week number;
//  2. GPS Klobuchar (LNAV subframe 4 page 18) from the RINEX header;
//  3. per epoch: SFRBX subframes of every ephemeris that core select_kepler()
//     picks at this epoch (on the whole RINEX navigation set) and that was not
//     sent yet, so each record arrives before its first use; then the epoch's RAWX.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "core/gnss/ephemeris_select.hpp"
#include "ports/rinex/rinex_nav_reader.hpp"
#include "ports/rinex/rinex_obs_reader.hpp"
#include "ports/tools/ubx_stream_writer.hpp"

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
  const NavView view = nav.view();
  ports::RinexObsReader reader;
  if (!reader.open(positional[0], &err)) {
    std::fprintf(stderr, "rinex_to_ubx: %s\n", err.to_string().c_str());
    return 2;
  }

  tools::UbxStreamWriter w;
  std::vector<bool> sent(nav.eph.size(), false);
  auto epoch = std::make_unique<ObsEpoch>();
  long epochs = 0;
  int ephemerides = 0, unsupported = 0, meas = 0;
  const int leap_s = nav.leap_seconds > 0 ? nav.leap_seconds : -1;
  while (max_epochs < 0 || epochs < max_epochs) {
    err = ports::ParseError{};
    if (!reader.next(epoch.get(), &err)) {
      if (err.set) {
        std::fprintf(stderr, "rinex_to_ubx: %s\n", err.to_string().c_str());
        return 2;
      }
      break;
    }
    if (epochs == 0) {
      auto empty = std::make_unique<ObsEpoch>();
      empty->time = add_s(epoch->time, -1.0);
      w.add_rawx(*empty, leap_s);
      if (nav.ion_gps.valid()) {
        int prn = 1;
        for (int i = 0; i < epoch->n; ++i)
          if (epoch->sats[i].sat.sys == GnssSystem::kGps) {
            prn = epoch->sats[i].sat.prn;
            break;
          }
        w.add_gps_klobuchar(nav.ion_gps, prn, epoch->time.tow_s());
      }
    }
    std::vector<int> need;
    for (int i = 0; i < epoch->n; ++i) {
      const SatId sat = epoch->sats[i].sat;
      if ((system_bit(sat.sys) & systems) == 0) continue;
      const int k = select_kepler(view, sat, epoch->time, false);
      if (k >= 0 && !sent[static_cast<std::size_t>(k)]) need.push_back(k);
    }
    std::sort(need.begin(), need.end());
    for (int k : need) {
      sent[static_cast<std::size_t>(k)] = true;
      if (w.add_ephemeris(nav.eph[static_cast<std::size_t>(k)]) == Status::kOk) ++ephemerides;
      else ++unsupported;
    }
    int m = 0;
    for (int i = 0; i < epoch->n; ++i)
      if (system_bit(epoch->sats[i].sat.sys) & systems) epoch->sats[m++] = epoch->sats[i];
    epoch->n = m;
    meas += w.add_rawx(*epoch, leap_s);
    ++epochs;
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
               epochs, meas, ephemerides, unsupported, w.frames(), b.size(), out_path.c_str());
  return epochs > 0 ? 0 : 2;
}
