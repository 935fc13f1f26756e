// A plain file as a byte port: read mode replays a recorded stream (kEnd at
// end of file), write mode creates/truncates it (NMEA logs, test outputs).
#pragma once
#include <string>

#include "ports/posix/byte_port.hpp"

namespace skyray::ports {

class FilePort final : public BytePort {
 public:
  enum class Mode { kRead, kWrite };
  FilePort(std::string path, Mode mode);
  ~FilePort() override;
  bool open();

 private:
  ReadChunk do_read(std::uint8_t* buf, std::size_t capacity, int timeout_ms) override;
  bool do_write(const std::uint8_t* data, std::size_t size) override;

  std::string path_;
  Mode mode_;
  int fd_ = -1;
};

}  // namespace skyray::ports
