#pragma once
// Keeps the records within max_incidents and max_total_mb by removing the
// oldest incident folders. Oldest means lowest incident number, not
// earliest name: a wall clock set wrong at boot must not make the newest
// incident look like the oldest. Only folders named like incidents are
// counted or removed. The current incident is never removed, nor any
// begun after it. Used by both writer threads, never the control thread.

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <mutex>
#include <string>
#include <vector>

#include "firetrack/app/records/record_files.hpp"
#include "status_board.hpp"

namespace firetrack::app::records::detail {

class SpaceKeeper {
 public:
  SpaceKeeper(std::filesystem::path directory, int max_incidents, std::uint64_t max_total_bytes,
              RecordFiles& files, StatusBoard& status);

  // The newest incident begun (set by the control thread): it and any
  // later one are never removed.
  void protect_from(std::uint64_t incident_number) {
    protected_from_.store(incident_number, std::memory_order_relaxed);
  }

  // Removes the oldest folders while either limit is exceeded, counting
  // `extra_bytes` about to be written, never `keep`. True where the limits
  // then hold.
  bool make_room(std::uint64_t extra_bytes, const std::vector<std::string>& keep);
  // After ENOSPC: removes the oldest folder not kept, whatever the limits.
  // True where one was removed.
  bool free_oldest(const std::vector<std::string>& keep);

  // The highest incident number in the directory, 0 if none.
  std::uint64_t highest_number();

 private:
  struct Folder {
    std::string name;
    std::uint64_t number = 0;
    std::uint64_t bytes = 0;
  };
  // Incident folders, oldest first.
  std::vector<Folder> incident_folders();
  bool removable(const Folder& folder, const std::vector<std::string>& keep) const;
  bool remove(const Folder& folder, const char* why);

  std::filesystem::path directory_;
  std::uint64_t max_incidents_;
  std::uint64_t max_total_bytes_;
  RecordFiles& files_;
  StatusBoard& status_;
  std::atomic<std::uint64_t> protected_from_{UINT64_MAX};
  std::mutex mutex_;  // one rotation at a time
};

}  // namespace firetrack::app::records::detail
