#include "firetrack/app/records/event_reader.hpp"

#include <fstream>
#include <iterator>

namespace firetrack::app::records {

EventsRead read_events(const std::filesystem::path& path) {
  EventsRead read;
  std::ifstream file(path, std::ios::binary);
  if (!file) {
    read.error = "cannot open " + path.string();
    return read;
  }
  const std::string text((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  if (file.bad()) {
    read.error = "cannot read " + path.string();
    return read;
  }
  std::size_t start = 0;
  for (std::size_t end = text.find('\n'); end != std::string::npos; end = text.find('\n', start)) {
    read.lines.emplace_back(text, start, end - start);
    start = end + 1;
  }
  // Bytes after the last '\n' are a line cut short: never one to trust.
  read.torn_tail_bytes = text.size() - start;
  read.torn_tail_discarded = read.torn_tail_bytes > 0;
  return read;
}

}  // namespace firetrack::app::records
