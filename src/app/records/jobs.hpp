#pragma once
// What the control thread hands the writer threads, through the queues.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <variant>

#include "firetrack/app/records/incident_log.hpp"
#include "firetrack/app/records/snapshot_marks.hpp"

namespace firetrack::app::records::detail {

struct BeginJob {
  std::uint64_t incident = 0;
  std::string folder_name;
  RecordTime at;
};

struct EventJob {
  std::uint64_t incident = 0;
  RecordTime at;
  std::string kind;
  nlohmann::json fields;
};

struct EndJob {
  std::uint64_t incident = 0;
  nlohmann::json summary;
};

using EventItem = std::variant<std::monostate, BeginJob, EventJob, EndJob>;

struct SnapshotJob {
  std::size_t slot = 0;  // the pool's slot holding the image
  std::filesystem::path folder;
  std::string file_name;
  SnapshotMarks marks;
  std::string caption;
};

}  // namespace firetrack::app::records::detail
