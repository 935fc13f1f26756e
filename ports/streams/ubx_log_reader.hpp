// A recorded u-blox log (dataset key gnss.ubx) as the run driver's GNSS
// input: the RXM-RAWX epochs one by one, and every broadcast ephemeris and
// Klobuchar set its RXM-SFRBX frames carry, collected into a NavData.
//
// Post-processing semantics: `open` decodes the whole log first, so an epoch
// may use an ephemeris that arrived later in the log - exactly what a RINEX
// navigation file converted from the same log (convbin) gives the RINEX path.
// The live path (skyray live, firmware) uses only what has arrived.
//
// Time: RAWX week + rcvTow is GPST already. The 10-bit LNAV week is resolved
// against the first RAWX week of the log (found in a first pass, so SFRBX
// frames logged before any RAWX are dated right) and then each RAWX week.
//
// Damage: frames failing their checksum or the message decoder are dropped
// and counted (the first one is reported with its byte offset in warnings());
// a cut-off last frame is counted too. Fatal (false, ParseError): the file
// cannot be read, holds no UBX frame, or no RAWX epoch.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/gnss/observation.hpp"
#include "ports/common/parse_error.hpp"
#include "ports/rinex/rinex_nav_reader.hpp"

namespace skyray::hal {
class UbxDecoder;
}

namespace skyray::ports {

struct UbxLogStats {
  std::uint32_t frames = 0, rawx = 0, sfrbx = 0, ephemerides = 0;
  std::uint32_t bad_checksum = 0, bad_message = 0;
  std::uint64_t bytes_skipped = 0;
  bool truncated_tail = false;  ///< the log ends inside a frame
};

class UbxLogReader {
 public:
  UbxLogReader();
  ~UbxLogReader();
  /// Reads the log and appends its ephemerides / Klobuchar / leap seconds to
  /// *nav (the caller finalizes it).
  bool open(const std::string& path, NavData* nav, ParseError* err);
  /// Next RAWX epoch with at least one measurement; false at the end.
  bool next(ObsEpoch* epoch);
  const UbxLogStats& stats() const { return stats_; }
  /// One line per kind of damage found (empty for a clean log).
  const std::vector<std::string>& warnings() const { return warnings_; }

 private:
  struct EpochSink;
  std::string path_;
  std::vector<std::uint8_t> bytes_;
  std::size_t pos_ = 0;
  std::unique_ptr<hal::UbxDecoder> decoder_;
  std::unique_ptr<EpochSink> sink_;
  UbxLogStats stats_;
  std::vector<std::string> warnings_;
};

/// Whole file into memory; false if it cannot be read.
bool read_binary_file(const std::string& path, std::vector<std::uint8_t>* out);

}  // namespace skyray::ports
