#pragma once
// A per-thread cache of the last few steady backgrounds: they depend on the
// seed and the scene only, and tests render many frames of one scene.

#include <array>
#include <cstdint>
#include <opencv2/core.hpp>

namespace firetrack::synthetic::drawing {

template <typename Make>
cv::Mat cached_background(cv::Size size, double level, std::uint64_t seed, Make make) {
  struct Entry {
    std::uint64_t seed = 0;
    cv::Size size;
    double level = 0.0;
    cv::Mat image;
  };
  thread_local std::array<Entry, 4> entries;
  thread_local std::size_t next = 0;
  for (const auto& e : entries) {
    if (!e.image.empty() && e.seed == seed && e.size == size && e.level == level) {
      return e.image;
    }
  }
  Entry& slot = entries[next];
  next = (next + 1) % entries.size();
  slot = Entry{seed, size, level, make()};
  return slot.image;
}

}  // namespace firetrack::synthetic::drawing
