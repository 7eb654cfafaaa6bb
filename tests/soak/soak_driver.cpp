// firetrack-soak (issue 8; docs/reliability.md): firetrackd on the simulated
// world for a day of simulated time, as fast as it runs. The day is a
// scenario written here: the fire alarm raised every --alarm-every-min
// minutes and reset by the panel --clear-after-min later, every
// --fire-every-th alarm with a fire to put out (the others false alarms),
// and the alarm line chattering between alarms and during some. Two BMS
// clients poll the status block throughout.
//
// At each simulated hour the daemon logs that hour's cycle times; the tool
// then reads the daemon's resident memory from /proc. It passes (exit 0)
// when the daemon answered every alarm, put out every fire, never faulted,
// kept answering the BMS, stopped cleanly, its memory stayed flat (the
// growth from the end of the first hours to the end within
// --max-rss-growth-mib) and its cycle times did not drift (the median of
// the last quarter's hourly p50 and p99 within --max-drift of the first
// quarter's, the first hour left out as warm-up). One JSON object on
// stdout, one line per hour on stderr.

#include <signal.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <random>
#include <regex>
#include <span>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "child_process.hpp"
#include "firetrack/common/statistics.hpp"
#include "run_process.hpp"
#include "sim_daemon_config.hpp"
#include "status_poller.hpp"

namespace {

using namespace std::chrono_literals;
using firetrack::testing_support::ChildProcess;
using firetrack::testing_support::text_of;

// A burning fire's lead on its alarm: the detector has seen it first.
constexpr double kFireLeadS = 30.0;
// Where fires may be: inside config/sim.toml's monitoring radius (65 m),
// outside the robot's own footprint.
constexpr double kNearestFireM = 8.0;
constexpr double kFarthestFireM = 45.0;

struct DayPlan {
  double hours = 24.0;
  double alarm_every_min = 60.0;
  double clear_after_min = 20.0;
  int fire_every = 2;
  bool chatter = true;
  unsigned seed = 1;
};

struct PlannedDay {
  std::string scenario_toml;
  int alarms = 0;
  int fires = 0;
  int chatters = 0;
};

PlannedDay plan_day(const DayPlan& plan) {
  std::mt19937 random(plan.seed);
  std::uniform_real_distribution<double> distance_m(kNearestFireM, kFarthestFireM);
  std::uniform_real_distribution<double> bearing_rad(-std::numbers::pi, std::numbers::pi);
  const double duration_s = plan.hours * 3600.0;
  const double every_s = plan.alarm_every_min * 60.0;
  const double clear_after_s = plan.clear_after_min * 60.0;
  std::ostringstream alarms;
  std::ostringstream fires;
  std::ostringstream faults;
  PlannedDay day;
  // The first alarm five minutes in: the daemon has settled in idle.
  for (double at_s = 300.0; at_s + clear_after_s < duration_s; at_s += every_s) {
    alarms << "[[alarm]]\nat_s = " << at_s << "\nclear_s = " << at_s + clear_after_s << "\n\n";
    if (day.alarms % plan.fire_every == 0) {
      const double r_m = distance_m(random);
      const double bearing = bearing_rad(random);
      fires << "[[fire]]\nx_m = " << r_m * std::cos(bearing)
            << "\ny_m = " << r_m * std::sin(bearing)
            << "\ndiameter_m = 0.5\nstart_s = " << at_s - kFireLeadS << "\n\n";
      ++day.fires;
    }
    if (plan.chatter) {
      // Between alarms, a contact bouncing for 3 s: no alarm may come of it.
      faults << "[[fault]]\nkind = \"alarm_chatter\"\nat_s = " << at_s + clear_after_s + 600.0
             << "\nduration_s = 3.0\ntoggle_s = 0.07\n\n";
      ++day.chatters;
      // Every third alarm, 2 s of chatter while it is raised: it must hold.
      if (day.alarms % 3 == 1) {
        faults << "[[fault]]\nkind = \"alarm_chatter\"\nat_s = " << at_s + 5.0
               << "\nduration_s = 2.0\ntoggle_s = 0.05\n\n";
        ++day.chatters;
      }
    }
    ++day.alarms;
  }
  std::ostringstream toml;
  toml << "# Written by firetrack-soak: " << plan.hours << " simulated hours.\n"
       << "duration_s = " << duration_s << "\nseed = " << plan.seed << "\n\n"
       << "[robot]\nheight_m = 25.0\nlink_m = 0.6\n\n[camera]\nwidth = 640\nheight = 360\n\n"
       << alarms.str() << fires.str() << faults.str();
  day.scenario_toml = toml.str();
  return day;
}

std::optional<double> resident_mib(pid_t pid) {
  std::ifstream status(text_of("/proc/", pid, "/status"));
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;  // kB
  }
  return std::nullopt;
}

struct Hour {
  int hour = 0;
  double p50_us = 0.0;
  double p99_us = 0.0;
  double max_us = 0.0;
  long long cycles = 0;
  int incidents = 0;
  double rss_mib = 0.0;
  double wall_s = 0.0;
};

// The hours after the first (warm-up): the first and the last quarter.
std::pair<std::vector<const Hour*>, std::vector<const Hour*>> quarters(
    const std::vector<Hour>& hours) {
  std::vector<const Hour*> settled;
  for (const Hour& hour : hours) {
    if (hour.hour > 1) settled.push_back(&hour);
  }
  const std::size_t quarter = std::max<std::size_t>(1, settled.size() / 4);
  if (settled.size() < 2) return {settled, settled};
  return {{settled.begin(), settled.begin() + static_cast<std::ptrdiff_t>(quarter)},
          {settled.end() - static_cast<std::ptrdiff_t>(quarter), settled.end()}};
}

double median_of(const std::vector<const Hour*>& hours, double Hour::*field) {
  std::vector<double> values;
  for (const Hour* hour : hours) values.push_back(hour->*field);
  return firetrack::median(std::move(values)).value_or(0.0);
}

std::map<std::string, int> incident_outcomes(const std::filesystem::path& records) {
  std::map<std::string, int> outcomes;
  if (!std::filesystem::is_directory(records)) return outcomes;
  for (const auto& entry : std::filesystem::directory_iterator(records)) {
    std::ifstream summary(entry.path() / "summary.json");
    if (!summary) continue;
    const nlohmann::json json = nlohmann::json::parse(summary, nullptr, false);
    ++outcomes[json.is_discarded() ? std::string("unreadable") : json.value("outcome", "none")];
  }
  return outcomes;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"firetrack-soak: firetrackd through a simulated day of alarms, fires and chatter"};
  DayPlan plan;
  double max_rss_growth_mib = 8.0;
  double max_drift = 0.25;
  std::string keep;
  app.add_option("--hours", plan.hours, "simulated hours")->check(CLI::Range(2.0, 168.0));
  app.add_option("--alarm-every-min", plan.alarm_every_min, "minutes between alarms")
      ->check(CLI::Range(10.0, 1440.0));
  app.add_option("--clear-after-min", plan.clear_after_min, "minutes until the panel resets")
      ->check(CLI::Range(3.0, 1440.0));
  app.add_option("--fire-every", plan.fire_every, "every n-th alarm has a fire")
      ->check(CLI::Range(1, 100));
  app.add_flag("!--no-chatter", plan.chatter, "no chattering alarm line");
  app.add_option("--seed", plan.seed, "where the fires are");
  app.add_option("--max-rss-growth-mib", max_rss_growth_mib, "allowed growth of resident memory")
      ->check(CLI::Range(0.0, 4096.0));
  app.add_option("--max-drift", max_drift, "allowed rise of the cycle times, a share")
      ->check(CLI::Range(0.0, 10.0));
  app.add_option("--keep", keep, "folder for the scenario, config, log and records (kept)");
  CLI11_PARSE(app, argc, argv);
  if (plan.clear_after_min >= plan.alarm_every_min) {
    std::cerr << "firetrack-soak: --clear-after-min must be less than --alarm-every-min\n";
    return 2;
  }

  using namespace firetrack::testing_support;
  const std::filesystem::path folder =
      keep.empty() ? fresh_folder("firetrack-soak") : std::filesystem::absolute(keep);
  std::filesystem::create_directories(folder);
  const PlannedDay day = plan_day(plan);
  const std::filesystem::path scenario = folder / "soak_day.toml";
  std::ofstream(scenario) << day.scenario_toml;
  const int port = free_port();
  const std::filesystem::path config_in_temp =
      sim_config("firetrack-soak.toml", scenario.string(), 0.0, port);
  const std::filesystem::path config = folder / "firetrack-soak.toml";
  std::filesystem::copy_file(config_in_temp, config,
                             std::filesystem::copy_options::overwrite_existing);
  std::filesystem::remove(config_in_temp);
  const std::filesystem::path records = folder / "records";
  std::filesystem::remove_all(records);
  std::filesystem::remove(std::filesystem::temp_directory_path() /
                          "firetrack-soak.toml.aim_map.json");

  std::cerr << "firetrack-soak: " << plan.hours << " simulated hours, " << day.alarms << " alarms, "
            << day.fires << " fires, " << day.chatters << " chatter spells; in " << folder.string()
            << "\n";
  const auto started = std::chrono::steady_clock::now();
  ChildProcess daemon(
      {built_executable("firetrackd"), "--config", config.string(), "--records", records.string()});
  std::vector<Hour> hours;
  std::vector<std::string> problems;
  StatusPolls bms;
  std::atomic<std::uint32_t> bms_incidents{0};
  std::atomic<bool> stop_polling{false};
  std::vector<std::thread> pollers;
  if (!daemon.wait_for_line("BMS status server: Modbus TCP", 30s)) {
    problems.push_back("firetrackd did not start: " + daemon.standard_error());
  } else {
    for (int i = 0; i < 2; ++i)
      pollers.emplace_back([&] {
        poll_status_block(port, 500ms, stop_polling, bms, [&](std::span<const std::uint16_t> r) {
          // Registers 35-36: incidents, uint32, high word first (docs/modbus.md).
          bms_incidents.store(static_cast<std::uint32_t>(r[35]) << 16 | r[36]);
        });
      });
    static const std::regex hour_line(
        R"(simulated hour ([0-9]+): cycle time p50 ([0-9]+) us, p99 ([0-9]+) us, max ([0-9]+) us over ([0-9]+) cycles; ([0-9]+) incidents)");
    std::size_t lines_seen = 0;
    const int last_hour = static_cast<int>(std::floor(plan.hours));
    while (hours.empty() || hours.back().hour < last_hour) {
      daemon.read_for(1s);
      if (daemon.wait_for_exit(0ms)) {
        problems.push_back("firetrackd exited before the day was over");
        break;
      }
      const auto& lines = daemon.timed_lines();
      for (; lines_seen < lines.size(); ++lines_seen) {
        std::smatch match;
        if (!std::regex_search(lines[lines_seen].text, match, hour_line)) continue;
        Hour hour;
        hour.hour = std::stoi(match[1]);
        hour.p50_us = std::stod(match[2]);
        hour.p99_us = std::stod(match[3]);
        hour.max_us = std::stod(match[4]);
        hour.cycles = std::stoll(match[5]);
        hour.incidents = std::stoi(match[6]);
        hour.rss_mib = resident_mib(daemon.pid()).value_or(0.0);
        hour.wall_s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
        std::fprintf(stderr,
                     "firetrack-soak: hour %2d: p50 %5.0f us, p99 %5.0f us, max %6.0f us, %d "
                     "incidents, RSS %.1f MiB (%.0f s of wall time)\n",
                     hour.hour, hour.p50_us, hour.p99_us, hour.max_us, hour.incidents, hour.rss_mib,
                     hour.wall_s);
        hours.push_back(hour);
      }
    }
  }
  stop_polling.store(true);
  for (std::thread& poller : pollers) poller.join();
  daemon.send_signal(SIGTERM);
  const std::optional<int> status = daemon.wait_for_exit(10s);
  std::ofstream(folder / "firetrackd.log") << daemon.standard_error();
  if (!status || *status != 0) problems.push_back("firetrackd did not stop cleanly on SIGTERM");

  // What the day asked of it.
  const std::string& log = daemon.standard_error();
  static const std::regex to_fault(R"(-> fault \()");
  const int faults = static_cast<int>(std::distance(
      std::sregex_iterator(log.begin(), log.end(), to_fault), std::sregex_iterator()));
  const std::map<std::string, int> outcomes = incident_outcomes(records);
  const int incidents = hours.empty() ? 0 : hours.back().incidents;
  if (faults > 0) problems.push_back(text_of(faults, " transitions to fault"));
  if (incidents < day.alarms) {
    problems.push_back(text_of(incidents, " incidents ended for ", day.alarms, " alarms"));
  }
  // Every fire's incident ends with it out, every false alarm's with none found.
  const auto count_of = [&](const std::string& outcome) {
    const auto found = outcomes.find(outcome);
    return found == outcomes.end() ? 0 : found->second;
  };
  if (count_of("extinguished") != day.fires ||
      count_of("no_fire_found") != day.alarms - day.fires) {
    problems.push_back(text_of("incident outcomes ", nlohmann::json(outcomes).dump(), " for ",
                               day.fires, " fires and ", day.alarms - day.fires, " false alarms"));
  }
  if (bms.failed.load() > 0) {
    problems.push_back(text_of(bms.failed.load(), " BMS requests unanswered"));
  }

  // Memory flat, cycle times without drift.
  const auto [first, last] = quarters(hours);
  double rss_growth_mib = 0.0;
  double p50_drift = 0.0;
  double p99_drift = 0.0;
  if (first.empty() || last.empty()) {
    problems.push_back("too few simulated hours to judge memory and drift");
  } else {
    rss_growth_mib = last.back()->rss_mib - first.back()->rss_mib;
    p50_drift = median_of(last, &Hour::p50_us) / median_of(first, &Hour::p50_us) - 1.0;
    p99_drift = median_of(last, &Hour::p99_us) / median_of(first, &Hour::p99_us) - 1.0;
    if (rss_growth_mib > max_rss_growth_mib) {
      problems.push_back(text_of("resident memory grew by ", rss_growth_mib, " MiB"));
    }
    if (p50_drift > max_drift) problems.push_back(text_of("cycle p50 drifted by ", p50_drift));
    if (p99_drift > max_drift) problems.push_back(text_of("cycle p99 drifted by ", p99_drift));
  }

  nlohmann::json hourly = nlohmann::json::array();
  for (const Hour& hour : hours) {
    hourly.push_back({{"hour", hour.hour},
                      {"cycle_p50_us", hour.p50_us},
                      {"cycle_p99_us", hour.p99_us},
                      {"cycle_max_us", hour.max_us},
                      {"cycles", hour.cycles},
                      {"incidents", hour.incidents},
                      {"rss_mib", hour.rss_mib},
                      {"wall_s", hour.wall_s}});
  }
  const nlohmann::json report = {
      {"simulated_hours", plan.hours},
      {"wall_s", std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count()},
      {"alarms", day.alarms},
      {"fires", day.fires},
      {"chatter_spells", day.chatters},
      {"incidents", incidents},
      {"outcomes", outcomes},
      {"faults", faults},
      {"bms_requests", bms.requests.load()},
      {"bms_unanswered", bms.failed.load()},
      {"bms_incidents", bms_incidents.load()},
      {"rss_growth_mib", rss_growth_mib},
      {"cycle_p50_drift", p50_drift},
      {"cycle_p99_drift", p99_drift},
      {"hours", hourly},
      {"folder", folder.string()},
      {"problems", problems},
  };
  std::cout << report.dump(1) << "\n";
  return problems.empty() ? 0 : 1;
}
