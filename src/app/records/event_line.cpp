#include "event_line.hpp"

#include <array>
#include <cmath>

#include "record_names.hpp"

namespace firetrack::app::records::detail {
namespace {

constexpr std::array<std::string_view, 4> kLeadingKeys = {"seq", "t_mono_s", "t_wall", "kind"};

bool leading_key(std::string_view key) {
  for (const std::string_view leading : kLeadingKeys) {
    if (key == leading) return true;
  }
  return false;
}

// Microseconds are plenty and keep the number short.
double monotonic_seconds(hal::Timestamp monotonic) {
  const double microseconds = static_cast<double>(
      std::chrono::duration_cast<std::chrono::microseconds>(monotonic.time_since_epoch()).count());
  return microseconds / 1e6;
}

}  // namespace

std::string dump_json(const nlohmann::json& value, int indent) {
  return value.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
}

std::string event_line(std::uint64_t seq, const RecordTime& at, std::string_view kind,
                       const nlohmann::json& fields) {
  nlohmann::ordered_json line;
  line["seq"] = seq;
  line["t_mono_s"] = monotonic_seconds(at.monotonic);
  line["t_wall"] = iso8601_utc_ms(at.wall);
  line["kind"] = std::string(kind);
  if (fields.is_object()) {
    for (const auto& [key, value] : fields.items()) {
      if (!leading_key(key)) line[key] = value;
    }
  } else if (!fields.is_null()) {
    line["value"] = fields;
  }
  std::string text = line.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
  text.push_back('\n');
  return text;
}

}  // namespace firetrack::app::records::detail
