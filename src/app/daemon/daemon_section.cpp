#include "firetrack/app/daemon/daemon_config.hpp"

namespace firetrack::app {

DaemonConfig read_daemon_config(config::TableReader& table,
                                const std::filesystem::path& config_folder) {
  using config::NumberRange;
  DaemonConfig daemon;
  daemon.realtime_priority =
      static_cast<int>(table.integer_or("realtime_priority", daemon.realtime_priority, 0, 99));
  daemon.lock_memory = table.boolean_or("lock_memory", daemon.lock_memory);
  daemon.cycle_budget_ms = table.number_or("cycle_budget_ms", daemon.cycle_budget_ms,
                                           NumberRange::between(0.0, 10000.0));
  daemon.log_level =
      table.choice_or("log_level", daemon.log_level, {"debug", "info", "warning", "error"});
  daemon.log_repeat_window_s = table.number_or("log_repeat_window_s", daemon.log_repeat_window_s,
                                               NumberRange::between(0.0, 3600.0));
  if (table.has("aim_map_file")) {
    const std::filesystem::path file = table.required_string("aim_map_file");
    daemon.aim_map_file = file.is_absolute() ? file : config_folder / file;
  }
  if (table.has("test_shots_directory")) {
    const std::filesystem::path folder = table.required_string("test_shots_directory");
    daemon.test_shots_directory = folder.is_absolute() ? folder : config_folder / folder;
  }
  table.reject_unknown_keys();
  return daemon;
}

}  // namespace firetrack::app
