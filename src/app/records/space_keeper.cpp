#include "space_keeper.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cerrno>

#include "firetrack/common/errno_text.hpp"
#include "record_names.hpp"

namespace firetrack::app::records::detail {

SpaceKeeper::SpaceKeeper(std::filesystem::path directory, int max_incidents,
                         std::uint64_t max_total_bytes, RecordFiles& files, StatusBoard& status)
    : directory_(std::move(directory)),
      max_incidents_(static_cast<std::uint64_t>(std::max(max_incidents, 1))),
      max_total_bytes_(max_total_bytes),
      files_(files),
      status_(status) {}

std::vector<SpaceKeeper::Folder> SpaceKeeper::incident_folders() {
  std::vector<FolderUsage> listed;
  const int error = files_.list_folders(directory_, listed);
  if (error != 0 && error != ENOENT) {
    status_.write_failed("list " + directory_.string() + ": " + errno_text(error));
  }
  std::vector<Folder> folders;
  for (const FolderUsage& usage : listed) {
    if (const auto number = incident_number(usage.name)) {
      folders.push_back({usage.name, *number, usage.bytes});
    }
  }
  std::sort(folders.begin(), folders.end(), [](const Folder& a, const Folder& b) {
    return a.number != b.number ? a.number < b.number : a.name < b.name;
  });
  return folders;
}

bool SpaceKeeper::removable(const Folder& folder, const std::vector<std::string>& keep) const {
  if (folder.number >= protected_from_.load(std::memory_order_relaxed)) return false;
  return std::find(keep.begin(), keep.end(), folder.name) == keep.end();
}

bool SpaceKeeper::remove(const Folder& folder, const char* why) {
  const int error = files_.remove_all(directory_ / folder.name);
  if (error != 0) {
    status_.write_failed("remove " + (directory_ / folder.name).string() + ": " +
                         errno_text(error));
    return false;
  }
  spdlog::info("incident records: removed {} ({} bytes): {}", folder.name, folder.bytes, why);
  return true;
}

bool SpaceKeeper::make_room(std::uint64_t extra_bytes, const std::vector<std::string>& keep) {
  const std::lock_guard lock(mutex_);
  std::vector<Folder> folders = incident_folders();
  std::uint64_t count = folders.size();
  std::uint64_t total_bytes = extra_bytes;
  for (const Folder& folder : folders) total_bytes += folder.bytes;
  for (const Folder& folder : folders) {
    if (count <= max_incidents_ && total_bytes <= max_total_bytes_) break;
    if (!removable(folder, keep)) continue;
    const char* why = count > max_incidents_ ? "more than max_incidents" : "over max_total_mb";
    if (!remove(folder, why)) break;
    --count;
    total_bytes -= folder.bytes;
  }
  return total_bytes <= max_total_bytes_;
}

bool SpaceKeeper::free_oldest(const std::vector<std::string>& keep) {
  const std::lock_guard lock(mutex_);
  for (const Folder& folder : incident_folders()) {
    if (removable(folder, keep)) return remove(folder, "the disk is full");
  }
  return false;
}

std::uint64_t SpaceKeeper::highest_number() {
  const std::lock_guard lock(mutex_);
  const std::vector<Folder> folders = incident_folders();
  return folders.empty() ? 0 : folders.back().number;
}

}  // namespace firetrack::app::records::detail
