#pragma once
// The daemon's own settings ([daemon]): scheduling, memory locking, the
// cycle-time budget and logging.

#include <filesystem>
#include <string>

namespace firetrack::app {

struct DaemonConfig {
  // SCHED_FIFO priority of the control thread, 1 to 99; 0: normal
  // scheduling. Refused (no CAP_SYS_NICE): a warning, and it carries on.
  int realtime_priority = 0;
  // mlockall, so that the control thread never waits on a page fault.
  bool lock_memory = false;
  // A cycle whose own work takes longer is an overrun, ms; 0: one frame
  // period of the camera.
  double cycle_budget_ms = 0.0;
  std::string log_level = "info";  // "debug", "info", "warning", "error"
  // The same message again within this window is counted, not printed, s.
  double log_repeat_window_s = 10.0;
  // Where the aim map the controller learns is kept (relative paths from
  // the configuration file's folder).
  std::filesystem::path aim_map_file = "/var/lib/firetrack/aim_map.json";
  // Where each test-shot sequence's shots file is written, for
  // firetrack-calibrate fit-compensation (relative as above).
  std::filesystem::path test_shots_directory = "/var/lib/firetrack/test-shots";
};

}  // namespace firetrack::app
