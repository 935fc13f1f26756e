// Fuzz target: dataset.yaml loader. Any text gives a config or a ParseError.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "ports/dataset/dataset_config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  skyray::ports::DatasetConfig cfg;
  skyray::ports::ParseError err;
  for (bool strict : {false, true}) {
    err = skyray::ports::ParseError{};
    if (!skyray::ports::parse_dataset_config(text, "fuzz.yaml", "/tmp/d", strict, &cfg, &err) &&
        (!err.set || err.message.empty()))
      std::abort();
  }
  return 0;
}
