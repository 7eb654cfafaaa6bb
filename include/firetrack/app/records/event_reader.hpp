#pragma once
// Reading an events.jsonl back. A line is whole only with its final '\n':
// a last line without one was cut short (kill -9, power loss, a full disk)
// and is discarded. Every whole line is one JSON object.

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace firetrack::app::records {

struct EventsRead {
  std::vector<std::string> lines;  // every whole line, without its '\n'
  bool torn_tail_discarded = false;
  std::size_t torn_tail_bytes = 0;
  std::string error;  // why the file could not be read; empty when it was
};

EventsRead read_events(const std::filesystem::path& path);

}  // namespace firetrack::app::records
