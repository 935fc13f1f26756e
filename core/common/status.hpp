// Status codes returned by every fallible core/ and hal/ function.
// Errors are values (libswiftnav / nanopb style): no exceptions, no errno.
#pragma once
#include <cstdint>

namespace skyray {

enum class Status : std::uint8_t {
  kOk = 0,
  kInvalidArgument,   ///< NaN, out-of-range or inconsistent input
  kCapacityExceeded,  ///< a fixed capacity would be exceeded
  kNotFound,          ///< e.g. no ephemeris for a satellite
  kTooFewSatellites,  ///< fewer usable measurements than unknowns
  kSingular,          ///< normal matrix not invertible
  kNotConverged,      ///< iteration limit reached
  kChiSquareFailed,   ///< residual test of the validation gate failed
  kGdopTooLarge,      ///< geometry test of the validation gate failed
  kNeedMoreData,      ///< streaming decoder: frame not complete yet
  kBadChecksum,
  kMalformed,
  kUnsupported,
};

/// Short stable name of a status (for logs and CSV files).
constexpr const char* to_string(Status s) {
  switch (s) {
    case Status::kOk: return "ok";
    case Status::kInvalidArgument: return "invalid-argument";
    case Status::kCapacityExceeded: return "capacity-exceeded";
    case Status::kNotFound: return "not-found";
    case Status::kTooFewSatellites: return "too-few-satellites";
    case Status::kSingular: return "singular";
    case Status::kNotConverged: return "not-converged";
    case Status::kChiSquareFailed: return "chi-square-failed";
    case Status::kGdopTooLarge: return "gdop-too-large";
    case Status::kNeedMoreData: return "need-more-data";
    case Status::kBadChecksum: return "bad-checksum";
    case Status::kMalformed: return "malformed";
    case Status::kUnsupported: return "unsupported";
  }
  return "unknown";
}

}  // namespace skyray
