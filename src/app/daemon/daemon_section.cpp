#include "firetrack/app/daemon/daemon_section.hpp"

#include "firetrack/config/read_keys.hpp"

namespace firetrack::app {

const config::Tables<DaemonConfig>& daemon_tables() {
  using config::NumberRange;
  static const config::Tables<DaemonConfig> tables{{
      "",
      "docs/daemon.md",
      {
          config::integer("realtime_priority", &DaemonConfig::realtime_priority, 0, 99, "",
                          "SCHED_FIFO priority of the control thread; 0: normal scheduling"),
          config::boolean("lock_memory", &DaemonConfig::lock_memory,
                          "mlockall, so that no page fault delays a cycle"),
          config::number("cycle_budget_ms", &DaemonConfig::cycle_budget_ms,
                         NumberRange::between(0.0, 10000.0), "ms",
                         "a cycle whose own work takes longer is an overrun; 0: one frame period"),
          config::choice("log_level", &DaemonConfig::log_level,
                         {"debug", "info", "warning", "error"}, "the least severe level logged"),
          config::number("log_repeat_window_s", &DaemonConfig::log_repeat_window_s,
                         NumberRange::between(0.0, 3600.0), "s",
                         "the same message again within this window is counted, not printed"),
          config::path("aim_map_file", &DaemonConfig::aim_map_file,
                       "where the learned aim map is kept"),
          config::path("test_shots_directory", &DaemonConfig::test_shots_directory,
                       "where each test-shot sequence's shots file is written"),
      },
  }};
  return tables;
}

DaemonConfig read_daemon_section(config::TableReader& table,
                                 const std::filesystem::path& config_folder) {
  DaemonConfig daemon;
  config::read_section(table, daemon_tables(), daemon, config_folder);
  return daemon;
}

}  // namespace firetrack::app
