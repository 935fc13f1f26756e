// A parse failure in a host-side reader: which file, which line, which field,
// and why. The CLI prints it as one line and exits with status 2.
#pragma once
#include <string>

namespace skyray::ports {

struct ParseError {
  std::string file;
  long line = 0;       ///< 1-based; 0 = not line-oriented (byte offset in message)
  std::string field;   ///< name of the offending field, e.g. "TGD" or "# / TYPES OF OBSERV"
  std::string message;
  bool set = false;

  std::string to_string() const {
    std::string s = file;
    if (line > 0) s += ":" + std::to_string(line);
    if (!field.empty()) s += ": field '" + field + "'";
    s += ": " + message;
    return s;
  }
};

inline bool fail(ParseError* err, const std::string& file, long line, const std::string& field,
                 const std::string& message) {
  if (err != nullptr && !err->set) {
    err->file = file;
    err->line = line;
    err->field = field;
    err->message = message;
    err->set = true;
  }
  return false;
}

}  // namespace skyray::ports
