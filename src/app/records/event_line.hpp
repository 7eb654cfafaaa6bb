#pragma once
// One line of events.jsonl: seq, t_mono_s, t_wall and kind first, then the
// caller's fields, and the '\n' that makes the line whole.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "firetrack/app/records/incident_log.hpp"

namespace firetrack::app::records::detail {

// A field named like one of the four leading keys is left out; fields that
// are not an object go under "value". Text that is not UTF-8 is replaced,
// never thrown about.
std::string event_line(std::uint64_t seq, const RecordTime& at, std::string_view kind,
                       const nlohmann::json& fields);

// JSON text that cannot throw on bad UTF-8.
std::string dump_json(const nlohmann::json& value, int indent = -1);

}  // namespace firetrack::app::records::detail
