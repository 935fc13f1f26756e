// Progress bar on stderr, only when stderr is a terminal (cli.md contract).
#pragma once
#include <chrono>
#include <cstdio>
#include <unistd.h>

namespace skyray::cli {

class Progress {
 public:
  explicit Progress(const char* what, long total = 0)
      : what_(what), total_(total), tty_(isatty(fileno(stderr)) != 0), start_(std::chrono::steady_clock::now()) {}
  void update(long done) {
    if (!tty_ || (done % 50) != 0) return;
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double rate = el > 0 ? static_cast<double>(done) / el : 0.0;
    if (total_ > 0) {
      const double left = rate > 0 ? static_cast<double>(total_ - done) / rate : 0.0;
      std::fprintf(stderr, "\r%s: %ld/%ld epochs, %.0f/s, %.0f s left   ", what_, done, total_, rate, left);
    } else {
      std::fprintf(stderr, "\r%s: %ld epochs, %.0f/s   ", what_, done, rate);
    }
  }
  void finish(long done) {
    if (tty_) std::fprintf(stderr, "\r%s: %ld epochs done%20s\n", what_, done, "");
  }

 private:
  const char* what_;
  long total_;
  bool tty_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace skyray::cli
