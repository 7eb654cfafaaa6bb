#include "record_names.hpp"

#include <cctype>
#include <cstdio>
#include <ctime>

namespace firetrack::app::records::detail {
namespace {

struct UtcParts {
  std::tm fields{};
  int milliseconds = 0;
};

UtcParts utc_parts(std::chrono::system_clock::time_point wall) {
  using namespace std::chrono;
  const auto since_epoch_ms = floor<milliseconds>(wall).time_since_epoch();
  const auto whole_s = floor<seconds>(since_epoch_ms);
  UtcParts parts;
  parts.milliseconds = static_cast<int>((since_epoch_ms - whole_s).count());
  const std::time_t seconds_value = static_cast<std::time_t>(whole_s.count());
  gmtime_r(&seconds_value, &parts.fields);
  return parts;
}

}  // namespace

std::string incident_folder_name(std::chrono::system_clock::time_point wall,
                                 std::uint64_t incident_number) {
  const UtcParts parts = utc_parts(wall);
  char text[64];
  std::snprintf(text, sizeof text, "%04d-%02d-%02dT%02d-%02d-%02dZ-%04llu",
                parts.fields.tm_year + 1900, parts.fields.tm_mon + 1, parts.fields.tm_mday,
                parts.fields.tm_hour, parts.fields.tm_min, parts.fields.tm_sec,
                static_cast<unsigned long long>(incident_number));
  return text;
}

std::optional<std::uint64_t> incident_number(std::string_view folder_name) {
  // YYYY-MM-DDTHH-MM-SSZ-N...: the fixed part is 20 characters, then '-'.
  constexpr std::string_view pattern = "dddd-dd-ddTdd-dd-ddZ-";
  if (folder_name.size() <= pattern.size() || folder_name.size() > pattern.size() + 19) {
    return std::nullopt;
  }
  for (std::size_t index = 0; index < pattern.size(); ++index) {
    const char wanted = pattern[index];
    const char found = folder_name[index];
    const bool matches =
        wanted == 'd' ? std::isdigit(static_cast<unsigned char>(found)) != 0 : found == wanted;
    if (!matches) return std::nullopt;
  }
  std::uint64_t number = 0;
  for (const char digit : folder_name.substr(pattern.size())) {
    if (std::isdigit(static_cast<unsigned char>(digit)) == 0) return std::nullopt;
    number = number * 10 + static_cast<std::uint64_t>(digit - '0');
  }
  return number;
}

std::string iso8601_utc_ms(std::chrono::system_clock::time_point wall) {
  const UtcParts parts = utc_parts(wall);
  char text[64];
  std::snprintf(text, sizeof text, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ",
                parts.fields.tm_year + 1900, parts.fields.tm_mon + 1, parts.fields.tm_mday,
                parts.fields.tm_hour, parts.fields.tm_min, parts.fields.tm_sec, parts.milliseconds);
  return text;
}

std::string snapshot_file_name(std::uint64_t index, std::string_view extension) {
  char text[48];
  std::snprintf(text, sizeof text, "snapshot-%04llu", static_cast<unsigned long long>(index));
  return std::string(text) + "." + std::string(extension);
}

}  // namespace firetrack::app::records::detail
