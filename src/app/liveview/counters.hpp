#pragma once
// What the live view counts, written by one thread and read by the HTTP
// threads for status.json.

#include <atomic>
#include <cstdint>

namespace firetrack::app::liveview {

struct LiveViewCounters {
  std::atomic<std::uint64_t> copies_posted{0};  // cycle copies handed to the encoder
  // Copies the encoder never took: it was still busy (the control thread
  // does not wait), or a newer copy replaced one not yet taken.
  std::atomic<std::uint64_t> frames_dropped{0};
  std::atomic<std::uint64_t> frames_encoded{0};  // JPEGs published
};

}  // namespace firetrack::app::liveview
