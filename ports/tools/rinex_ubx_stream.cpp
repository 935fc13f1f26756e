#include "ports/tools/rinex_ubx_stream.hpp"

#include <algorithm>
#include <memory>
#include <vector>

#include "core/gnss/ephemeris_select.hpp"
#include "ports/rinex/rinex_obs_reader.hpp"

namespace skyray::tools {

bool rinex_to_ubx_stream(const std::string& obs_path, const ports::NavData& nav, SystemMask systems, long max_epochs,
                         UbxStreamWriter* w, RinexUbxStats* stats, ports::ParseError* err) {
  *stats = RinexUbxStats{};
  const NavView view = nav.view();
  ports::RinexObsReader reader;
  if (!reader.open(obs_path, err)) return false;
  std::vector<bool> sent(nav.eph.size(), false);
  auto epoch = std::make_unique<ObsEpoch>();
  const int leap_s = nav.leap_seconds > 0 ? nav.leap_seconds : -1;
  while (max_epochs < 0 || stats->epochs < max_epochs) {
    if (!reader.next(epoch.get(), err)) {
      if (err->set) return false;
      break;
    }
    if (stats->epochs == 0) {
      auto empty = std::make_unique<ObsEpoch>();
      empty->time = add_s(epoch->time, -1.0);
      w->add_rawx(*empty, leap_s);
      if (nav.ion_gps.valid()) {
        int prn = 1;
        for (int i = 0; i < epoch->n; ++i)
          if (epoch->sats[i].sat.sys == GnssSystem::kGps) {
            prn = epoch->sats[i].sat.prn;
            break;
          }
        w->add_gps_klobuchar(nav.ion_gps, prn, epoch->time.tow_s());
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
      if (w->add_ephemeris(nav.eph[static_cast<std::size_t>(k)]) == Status::kOk) ++stats->ephemerides;
      else ++stats->unsupported;
    }
    int m = 0;
    for (int i = 0; i < epoch->n; ++i)
      if (system_bit(epoch->sats[i].sat.sys) & systems) epoch->sats[m++] = epoch->sats[i];
    epoch->n = m;
    stats->measurements += w->add_rawx(*epoch, leap_s);
    ++stats->epochs;
  }
  return true;
}

}  // namespace skyray::tools
