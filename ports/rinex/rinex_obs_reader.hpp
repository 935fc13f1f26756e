// RINEX 2.10/2.11 and 3.02-3.05 observation files, read epoch by epoch into
// core ObsEpoch. Signal selection per band follows RTKLIB b34 (highest code
// priority wins a frequency slot; RINEX 2 codes converted as convbin/rnx2rtkp
// do; RINEX <= 3.02 BeiDou "1x" codes are B1I and become "2x").
#pragma once
#include <array>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "core/gnss/observation.hpp"
#include "ports/common/parse_error.hpp"

namespace skyray::ports {

struct ObsHeader {
  double version = 0.0;
  char file_system = 'G';
  std::string marker;
  double approx_pos_ecef_m[3] = {0, 0, 0};
  char time_system[4] = "GPS";
};

class RinexObsReader {
 public:
  bool open(const std::string& path, ParseError* err);
  /// Parse from memory (fuzzing, tests).
  bool open_text(const std::string& text, const std::string& name, ParseError* err);
  /// Next epoch with observations. Returns false at the end (err unset) or on error (err set).
  bool next(ObsEpoch* epoch, ParseError* err);
  const ObsHeader& header() const { return header_; }
  long line_number() const { return line_no_; }

 private:
  struct TypeSlot {
    char kind = 0;  // 'C','L','D','S'
    SignalCode code;
    int slot = -1;  // frequency slot, -1 = not kept
  };
  bool read_line(std::string* line);
  bool parse_header(ParseError* err);
  void assign_slots();
  bool parse_epoch_v3(const std::string& line, ObsEpoch* epoch, ParseError* err);
  bool parse_epoch_v2(const std::string& line, ObsEpoch* epoch, ParseError* err);
  bool parse_sat_values(const std::string& data, int sys_index, SatObs* so, ParseError* err);
  bool fail_here(ParseError* err, const std::string& field, const std::string& msg);
  GnssTime to_gpst(const GnssTime& t) const;

  std::unique_ptr<std::istream> in_;
  std::string name_;
  long line_no_ = 0;
  ObsHeader header_;
  // Observation types per system letter index (G R E C J S I) in file order.
  std::array<std::vector<TypeSlot>, 8> types_;
  std::vector<std::string> v2_types_;
};

int system_slot_index(GnssSystem sys);

}  // namespace skyray::ports
