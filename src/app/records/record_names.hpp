#pragma once
// Names and times as the records spell them: folder names that sort by
// time and carry the incident's number, ISO 8601 wall times.

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace firetrack::app::records::detail {

// "2026-12-14T20-31-05Z-0007": colons left out, as some tools mishandle
// them in file names.
std::string incident_folder_name(std::chrono::system_clock::time_point wall,
                                 std::uint64_t incident_number);
// The number at the end of a folder name made above; nullopt for any other
// name.
std::optional<std::uint64_t> incident_number(std::string_view folder_name);

// "2026-12-14T20:31:05.123Z".
std::string iso8601_utc_ms(std::chrono::system_clock::time_point wall);

// "snapshot-0003.jpg".
std::string snapshot_file_name(std::uint64_t index, std::string_view extension);

}  // namespace firetrack::app::records::detail
