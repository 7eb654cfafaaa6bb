#pragma once
// Hands the latest value from one writer thread to any number of reader
// threads without ever making the writer wait: a sequence lock over atomic
// words. publish() stores the words between two increments of a sequence
// counter; latest() copies them and retries if the counter moved meanwhile.
//
// Why a sequence lock: the writer (the control thread) must never block or
// spin, which rules out a mutex; a double buffer with an atomic index still
// lets a slow reader see its buffer overwritten. Here the writer is
// wait-free (a fixed number of stores) and only readers ever retry, and
// every word is a std::atomic, so that a torn read is detected rather than
// being a data race. One writer only.

#include <array>
#include <atomic>
#include <cstdint>
#include <cstring>
#include <thread>
#include <type_traits>

namespace firetrack::app::bms {

template <typename T>
class SnapshotChannel {
  static_assert(std::is_trivially_copyable_v<T>, "copied word by word");
  static_assert(std::is_default_constructible_v<T>);

 public:
  SnapshotChannel() { store(T{}); }
  SnapshotChannel(const SnapshotChannel&) = delete;
  SnapshotChannel& operator=(const SnapshotChannel&) = delete;

  // From the writer thread only. Never blocks, never allocates.
  void publish(const T& value) noexcept {
    const std::uint64_t sequence = sequence_.load(std::memory_order_relaxed);
    sequence_.store(sequence + 1, std::memory_order_relaxed);  // odd: writing
    std::atomic_thread_fence(std::memory_order_release);
    store(value);
    sequence_.store(sequence + 2, std::memory_order_release);
  }

  // The last value published (T{} before any), never a mix of two.
  T latest() const noexcept {
    Words words{};
    for (;;) {
      const std::uint64_t before = sequence_.load(std::memory_order_acquire);
      if ((before & 1U) == 0) {
        for (std::size_t index = 0; index < kWords; ++index) {
          words[index] = words_[index].load(std::memory_order_relaxed);
        }
        std::atomic_thread_fence(std::memory_order_acquire);
        if (sequence_.load(std::memory_order_relaxed) == before) break;
      }
      std::this_thread::yield();  // the writer is mid-copy: let it finish
    }
    T value;
    std::memcpy(static_cast<void*>(&value), words.data(), sizeof(T));  // trivially copyable
    return value;
  }

  std::uint64_t publications() const noexcept {
    return sequence_.load(std::memory_order_acquire) / 2;
  }

 private:
  static constexpr std::size_t kWords =
      (sizeof(T) + sizeof(std::uint64_t) - 1) / sizeof(std::uint64_t);
  using Words = std::array<std::uint64_t, kWords>;

  void store(const T& value) noexcept {
    Words words{};
    std::memcpy(words.data(), &value, sizeof(T));
    for (std::size_t index = 0; index < kWords; ++index) {
      words_[index].store(words[index], std::memory_order_relaxed);
    }
  }

  std::atomic<std::uint64_t> sequence_{0};
  std::array<std::atomic<std::uint64_t>, kWords> words_{};
};

}  // namespace firetrack::app::bms
