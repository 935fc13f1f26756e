// RINEX 3.04 observation file writer for the simulated epochs (RINEX 3.04
// spec, IGS/RTCM 2018: header labels in columns 61-80, epoch record "> ...",
// observation F14.3 + LLI + SSI). Signals: GPS/Galileo C1C L1C D1C S1C,
// BDS B1I C2I L2I D2I S2I.
#pragma once
#include <string>
#include <vector>

#include "ports/sim/gnss_sim.hpp"

namespace skyray::sim {

bool write_rinex_obs(const std::string& path, const std::vector<GnssEpoch>& epochs, SystemMask systems,
                     const Eigen::Vector3d& approx_ecef_m, double interval_s);

}  // namespace skyray::sim
