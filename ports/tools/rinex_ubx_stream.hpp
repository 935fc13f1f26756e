// RINEX observation file + navigation data -> a recorded u-blox stream, laid
// out as a receiver sends it (the layout of rinex_to_ubx and of the
// simulator's gnss/raw.ubx):
//  1. one RAWX with no measurements 1 s before the first epoch (the receiver
//     knows the time before it tracks anything); it gives the decoder the GPS
//     week that resolves the 10-bit LNAV week number;
//  2. GPS Klobuchar (LNAV subframe 4 page 18) from the RINEX header;
//  3. per epoch: SFRBX subframes of every ephemeris that core select_kepler()
//     picks at this epoch (on the whole navigation set) and that was not sent
//     yet, so each record arrives before its first use; then the epoch's RAWX.
#pragma once
#include <string>

#include "core/gnss/sat_id.hpp"
#include "ports/common/parse_error.hpp"
#include "ports/rinex/rinex_nav_reader.hpp"
#include "ports/tools/ubx_stream_writer.hpp"

namespace skyray::tools {

struct RinexUbxStats {
  long epochs = 0;
  int measurements = 0, ephemerides = 0, unsupported = 0;
};

/// Appends the stream to *w. Only satellites of `systems` are written;
/// max_epochs < 0 means all. False with *err set on a malformed obs file.
bool rinex_to_ubx_stream(const std::string& obs_path, const ports::NavData& nav, SystemMask systems, long max_epochs,
                         UbxStreamWriter* w, RinexUbxStats* stats, ports::ParseError* err);

}  // namespace skyray::tools
