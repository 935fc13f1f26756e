// Fuzz target: RINEX observation reader on arbitrary text. Every input must end
// in a clean "end of data" or a ParseError naming a line and field — never a
// crash, hang or out-of-bounds read (ASan/UBSan in the fuzz build).
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <string>

#include "ports/rinex/rinex_obs_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  skyray::ports::RinexObsReader reader;
  skyray::ports::ParseError err;
  if (!reader.open_text(text, "fuzz.obs", &err)) {
    if (!err.set || err.message.empty()) std::abort();  // a failure must say why
    return 0;
  }
  auto epoch = std::make_unique<skyray::ObsEpoch>();
  for (int i = 0; i < 100000; ++i) {
    err = skyray::ports::ParseError{};
    if (!reader.next(epoch.get(), &err)) {
      if (err.set && (err.message.empty() || err.line <= 0)) std::abort();
      break;
    }
    if (epoch->n < 0 || epoch->n > skyray::kMaxObsPerEpoch) std::abort();
  }
  return 0;
}
