// Result<T>: a value or a Status, the expected-like return type of core/.
// Deliberately tiny: T must be default-constructible and cheap to copy.
#pragma once
#include "core/common/status.hpp"

namespace skyray {

template <typename T>
class Result {
 public:
  Result(const T& value) : value_(value), status_(Status::kOk) {}  // NOLINT: implicit by design
  Result(Status status) : value_(), status_(status) {}             // NOLINT
  bool ok() const { return status_ == Status::kOk; }
  Status status() const { return status_; }
  const T& value() const { return value_; }
  T& value() { return value_; }
  const T* operator->() const { return &value_; }

 private:
  T value_;
  Status status_;
};

}  // namespace skyray
