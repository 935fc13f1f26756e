// Where real-data tests find ../shared/data. A real-data test that cannot find
// its files FAILS (never skips): ./skyray.sh test leaves the 'realdata' label out
// and says so loudly when the folder is absent.
#pragma once
#include <cstdlib>
#include <string>

namespace skyray::test {

inline std::string shared_data_dir() {
  if (const char* env = std::getenv("SKYRAY_SHARED_DATA"); env != nullptr && env[0] != '\0') return env;
  return SKYRAY_DEFAULT_SHARED_DATA;
}
inline std::string shared_data(const std::string& rel) { return shared_data_dir() + "/" + rel; }
inline std::string source_dir() { return SKYRAY_SOURCE_DIR; }
inline std::string bundled_data(const std::string& rel) { return source_dir() + "/tests/data/" + rel; }

}  // namespace skyray::test
