#pragma once
// Helpers for the records tests: a temporary folder that removes itself, a
// bounded wait for a condition, small file reads.

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "firetrack/app/records/event_reader.hpp"
#include "firetrack/app/records/incident_log.hpp"
#include "firetrack/app/records/records_config.hpp"

namespace firetrack::app::records::testing {

class TempDir {
 public:
  TempDir() {
    std::string pattern = (std::filesystem::temp_directory_path() / "records-test-XXXXXX").string();
    path_ = ::mkdtemp(pattern.data());
  }
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// Polls `condition` until it holds or `limit` passes: generous, so that a
// busy machine does not fail a test that is right.
inline bool wait_until(const std::function<bool()>& condition,
                       std::chrono::milliseconds limit = std::chrono::seconds(5)) {
  const auto until = std::chrono::steady_clock::now() + limit;
  while (!condition()) {
    if (std::chrono::steady_clock::now() >= until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return true;
}

inline std::string file_text(const std::filesystem::path& path) {
  std::ifstream file(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
}

inline void write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// Every whole line of an events file, parsed.
inline std::vector<nlohmann::json> events_in(const std::filesystem::path& path) {
  std::vector<nlohmann::json> events;
  for (const std::string& line : read_events(path).lines) {
    events.push_back(nlohmann::json::parse(line));
  }
  return events;
}

// The events of one kind.
inline std::vector<nlohmann::json> of_kind(const std::vector<nlohmann::json>& events,
                                           const std::string& kind) {
  std::vector<nlohmann::json> found;
  for (const nlohmann::json& event : events) {
    if (event.value("kind", "") == kind) found.push_back(event);
  }
  return found;
}

inline RecordsConfig config_in(const std::filesystem::path& directory) {
  RecordsConfig config;
  config.directory = directory;
  return config;
}

// Opens an incident now, on both clocks.
inline std::string begin_now(IncidentLog& log) {
  const RecordTime now = RecordTime::now();
  return log.begin_incident(now.monotonic, now.wall);
}

}  // namespace firetrack::app::records::testing
