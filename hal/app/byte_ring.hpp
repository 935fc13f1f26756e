// Single-producer single-consumer byte ring for a UART receive path: the
// interrupt handler pushes, the main loop pops. Fixed capacity (a power of
// two, so the free-running 32-bit indices wrap cleanly), no locks: each index
// is written by one side only, and the release/acquire pair orders the data
// bytes before the index that publishes them (C++11 memory model; on a
// single-core Cortex-M7 this compiles to plain loads/stores plus DMB).
#pragma once
#include <atomic>
#include <cstddef>
#include <cstdint>

namespace skyray::hal {

template <std::uint32_t Capacity>
class ByteRing {
  static_assert(Capacity >= 2 && (Capacity & (Capacity - 1)) == 0, "capacity must be a power of two");

 public:
  static constexpr std::uint32_t kCapacity = Capacity;

  /// Producer (ISR): copies what fits, returns the count; the rest is counted as overrun.
  std::size_t push(const std::uint8_t* data, std::size_t n) {
    const std::uint32_t head = head_.load(std::memory_order_relaxed);
    const std::uint32_t tail = tail_.load(std::memory_order_acquire);
    const std::uint32_t free_bytes = Capacity - (head - tail);
    const std::uint32_t k = n < free_bytes ? static_cast<std::uint32_t>(n) : free_bytes;
    for (std::uint32_t i = 0; i < k; ++i) buf_[(head + i) & (Capacity - 1)] = data[i];
    head_.store(head + k, std::memory_order_release);
    overrun_bytes_ += static_cast<std::uint32_t>(n - k);
    return k;
  }
  /// Consumer (main loop): copies up to `cap` bytes out, returns the count.
  std::size_t pop(std::uint8_t* out, std::size_t cap) {
    const std::uint32_t tail = tail_.load(std::memory_order_relaxed);
    const std::uint32_t head = head_.load(std::memory_order_acquire);
    const std::uint32_t used = head - tail;
    const std::uint32_t k = cap < used ? static_cast<std::uint32_t>(cap) : used;
    for (std::uint32_t i = 0; i < k; ++i) out[i] = buf_[(tail + i) & (Capacity - 1)];
    tail_.store(tail + k, std::memory_order_release);
    return k;
  }
  std::size_t size() const { return head_.load(std::memory_order_acquire) - tail_.load(std::memory_order_acquire); }
  /// Bytes the producer could not store (written by the producer only).
  std::uint32_t overrun_bytes() const { return overrun_bytes_; }

 private:
  std::uint8_t buf_[Capacity] = {};
  std::atomic<std::uint32_t> head_{0};
  std::atomic<std::uint32_t> tail_{0};
  std::uint32_t overrun_bytes_ = 0;
};

}  // namespace skyray::hal
