// firetrack-load (issue 8): the BMS status server under load while
// firetrackd runs a simulated incident in real time. Two runs of the same
// incident, the first unloaded, the second with --pollers clients each
// polling the whole status block at --rate-hz, --malformed clients sending
// broken frames and --half-open connections that send half a request and
// go silent. It passes (exit 0) when the loaded daemon did not crash, every
// well-formed request was answered, the incident's outcome and its states
// are those of the unloaded run, and the loaded cycle p99 is within
// --p99-tolerance of the unloaded one. The p99 compared is of the control
// thread's CPU time per cycle: the BMS must not add work to the control
// thread, and on a shared machine (or a virtual one) the wall-clock cycle
// also counts the time the thread waited for a core, which other processes
// change between the two runs (a wall-clock p99 2.3 times the unloaded one
// was seen at load 8 with nothing wrong). The wall-clock figures are
// reported beside. One JSON object on stdout.

#include <arpa/inet.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "child_process.hpp"
#include "run_process.hpp"
#include "sim_daemon_config.hpp"
#include "status_poller.hpp"

namespace {

using namespace std::chrono_literals;
using firetrack::testing_support::ChildProcess;
using Clock = std::chrono::steady_clock;

struct Counts {
  firetrack::testing_support::StatusPolls polls;
  std::atomic<std::uint64_t> malformed_sent{0};
  std::atomic<std::uint64_t> half_open_closed_by_server{0};
};

int connect_raw(int port) {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<std::uint16_t>(port));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0) {
    close(fd);
    return -1;
  }
  timeval timeout{0, 200000};
  setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);
  return fd;
}

// Frames a server must refuse or drop: random bytes, a wrong protocol id, a
// length that disagrees with the body, an unknown function, a cut header.
std::vector<std::uint8_t> malformed_frame(std::mt19937& random) {
  std::uniform_int_distribution<int> byte(0, 255);
  std::vector<std::uint8_t> frame;
  switch (random() % 5) {
    case 0:
      frame.resize(1 + random() % 300);
      for (auto& b : frame) b = static_cast<std::uint8_t>(byte(random));
      break;
    case 1:
      frame = {0, 1, 0x12, 0x34, 0, 6, 1, 4, 0, 0, 0, 10};  // protocol id 0x1234
      break;
    case 2:
      frame = {0, 2, 0, 0, 0, 40, 1, 4, 0, 0, 0, 10};  // says 40 bytes follow, 6 do
      break;
    case 3:
      frame = {0, 3, 0, 0, 0, 6, 1, 0x2B, 0x0E, 1, 0, 0};  // device identification
      break;
    default:
      frame = {0, 4, 0};  // half a header, then the connection closes
      break;
  }
  return frame;
}

void send_malformed(int port, const std::atomic<bool>& stop, Counts& counts, unsigned seed) {
  std::mt19937 random(seed);
  while (!stop.load()) {
    const int fd = connect_raw(port);
    if (fd >= 0) {
      const std::vector<std::uint8_t> frame = malformed_frame(random);
      if (send(fd, frame.data(), frame.size(), MSG_NOSIGNAL) > 0)
        counts.malformed_sent.fetch_add(1);
      std::uint8_t answer[260];
      static_cast<void>(recv(fd, answer, sizeof answer, 0));
      close(fd);
    }
    std::this_thread::sleep_for(50ms);
  }
}

void hold_half_open(int port, const std::atomic<bool>& stop, Counts& counts) {
  while (!stop.load()) {
    const int fd = connect_raw(port);
    if (fd < 0) {
      std::this_thread::sleep_for(100ms);
      continue;
    }
    const std::uint8_t half[] = {0, 9, 0, 0};
    send(fd, half, sizeof half, MSG_NOSIGNAL);
    // Silent until the server gives up on it (its frame timeout).
    while (!stop.load()) {
      std::uint8_t byte;
      const ssize_t got = recv(fd, &byte, 1, 0);
      if (got == 0) {
        counts.half_open_closed_by_server.fetch_add(1);
        break;
      }
    }
    close(fd);
  }
}

struct RunResult {
  bool exited_cleanly = false;
  // The control thread's CPU time per cycle.
  std::optional<double> p99_us;
  std::optional<double> p50_us;
  // The wall-clock cycle (frame handed over to outputs written).
  std::optional<double> wall_p99_us;
  std::optional<double> wall_p50_us;
  std::string outcome;
  std::vector<std::string> states;
  std::string log_tail;
};

RunResult run_daemon(const std::filesystem::path& config, const std::filesystem::path& records,
                     double duration_s, const std::function<void()>& during) {
  std::filesystem::remove_all(records);
  ChildProcess daemon({firetrack::testing_support::built_executable("firetrackd"), "--config",
                       config.string(), "--records", records.string()});
  RunResult result;
  if (!daemon.wait_for_line("BMS status server: Modbus TCP", 20s)) {
    result.log_tail = daemon.standard_error();
    return result;
  }
  std::thread load;
  if (during) load = std::thread(during);
  daemon.read_for(std::chrono::milliseconds(static_cast<int>(duration_s * 1000.0)));
  if (load.joinable()) load.join();
  daemon.send_signal(SIGTERM);
  const std::optional<int> status = daemon.wait_for_exit(10s);
  result.exited_cleanly = status && *status == 0;
  const std::string& log = daemon.standard_error();
  std::smatch match;
  static const std::regex cpu(
      R"(control thread CPU time per cycle: p50 ([0-9]+) us, p99 ([0-9]+) us)");
  if (std::regex_search(log, match, cpu)) {
    result.p50_us = std::stod(match[1]);
    result.p99_us = std::stod(match[2]);
  }
  static const std::regex stopping(R"(stopping: .* cycles, p50 ([0-9]+) us, p99 ([0-9]+) us)");
  if (std::regex_search(log, match, stopping)) {
    result.wall_p50_us = std::stod(match[1]);
    result.wall_p99_us = std::stod(match[2]);
  }
  static const std::regex transition(R"(-> ([a-z_]+) \()");
  for (auto it = std::sregex_iterator(log.begin(), log.end(), transition);
       it != std::sregex_iterator(); ++it) {
    result.states.push_back((*it)[1]);
  }
  for (const auto& entry : std::filesystem::directory_iterator(records)) {
    std::ifstream summary(entry.path() / "summary.json");
    if (!summary) continue;
    const nlohmann::json json = nlohmann::json::parse(summary, nullptr, false);
    if (!json.is_discarded()) result.outcome = json.value("outcome", "");
  }
  result.log_tail = log.size() > 2000 ? log.substr(log.size() - 2000) : log;
  return result;
}

nlohmann::json to_json(const RunResult& run) {
  return {
      {"exited_cleanly", run.exited_cleanly},
      {"cycle_cpu_p50_us", run.p50_us ? nlohmann::json(*run.p50_us) : nlohmann::json()},
      {"cycle_cpu_p99_us", run.p99_us ? nlohmann::json(*run.p99_us) : nlohmann::json()},
      {"cycle_wall_p50_us", run.wall_p50_us ? nlohmann::json(*run.wall_p50_us) : nlohmann::json()},
      {"cycle_wall_p99_us", run.wall_p99_us ? nlohmann::json(*run.wall_p99_us) : nlohmann::json()},
      {"outcome", run.outcome},
      {"states", run.states}};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"firetrack-load: the BMS server under load during a real-time simulated incident"};
  double duration_s = 60.0;
  int pollers = 32;
  double rate_hz = 50.0;
  int malformed = 2;
  int half_open = 4;
  double p99_tolerance = 0.10;
  std::string scenario = "paper_25_25.toml";
  app.add_option("--duration", duration_s, "seconds of each run")->check(CLI::Range(1.0, 3600.0));
  app.add_option("--pollers", pollers, "clients polling the status block")
      ->check(CLI::Range(0, 56));
  app.add_option("--rate-hz", rate_hz, "polls per second per client")
      ->check(CLI::Range(0.1, 1000.0));
  app.add_option("--malformed", malformed, "clients sending malformed frames")
      ->check(CLI::Range(0, 4));
  app.add_option("--half-open", half_open, "connections left half-open")->check(CLI::Range(0, 4));
  app.add_option("--p99-tolerance", p99_tolerance,
                 "allowed rise of the control thread's CPU time p99 per cycle, a share")
      ->check(CLI::Range(0.0, 10.0));
  app.add_option("--scenario", scenario, "scenario file name in scenarios/");
  CLI11_PARSE(app, argc, argv);

  using namespace firetrack::testing_support;
  const int port = free_port();
  // Named by the process: another checkout's suite may run at once.
  const std::string name = "firetrack-load-" + std::to_string(::getpid());
  const std::filesystem::path config = sim_config(name + ".toml", scenario, 1.0, port);
  {
    // Room for every client at once, the control thread at its product
    // priority (it is what keeps the cycle unaffected on the robot).
    std::ifstream in(config);
    std::stringstream text;
    text << in.rdbuf();
    std::string body = text.str();
    body.replace(body.find("[bms]\n"), 6, "[bms]\nmax_clients = 64\nframe_timeout_s = 1.0\n");
    body.replace(body.find("[daemon]\n"), 9, "[daemon]\nrealtime_priority = 50\n");
    std::ofstream(config) << body;
  }
  const std::filesystem::path records = std::filesystem::temp_directory_path() / name;

  std::cerr << "firetrack-load: unloaded run, " << duration_s << " s\n";
  const RunResult unloaded = run_daemon(config, records / "unloaded", duration_s, {});
  Counts counts;
  std::atomic<bool> stop{false};
  std::cerr << "firetrack-load: loaded run, " << pollers << " pollers at " << rate_hz << " Hz, "
            << malformed << " malformed, " << half_open << " half-open\n";
  const RunResult loaded = run_daemon(config, records / "loaded", duration_s, [&] {
    std::vector<std::thread> clients;
    for (int i = 0; i < pollers; ++i) {
      clients.emplace_back([&] {
        firetrack::testing_support::poll_status_block(
            port,
            std::chrono::duration_cast<std::chrono::nanoseconds>(
                std::chrono::duration<double>(1.0 / rate_hz)),
            stop, counts.polls);
      });
    }
    for (int i = 0; i < malformed; ++i) {
      clients.emplace_back(send_malformed, port, std::cref(stop), std::ref(counts),
                           static_cast<unsigned>(i + 1));
    }
    for (int i = 0; i < half_open; ++i) {
      clients.emplace_back(hold_half_open, port, std::cref(stop), std::ref(counts));
    }
    std::this_thread::sleep_for(
        std::chrono::milliseconds(static_cast<int>(duration_s * 1000.0) - 500));
    stop.store(true);
    for (std::thread& client : clients) client.join();
  });

  std::vector<std::string> problems;
  if (!unloaded.exited_cleanly || !unloaded.p99_us) {
    problems.push_back("the unloaded run did not end cleanly: " + unloaded.log_tail);
  }
  if (!loaded.exited_cleanly || !loaded.p99_us) {
    problems.push_back("the loaded run did not end cleanly: " + loaded.log_tail);
  }
  if (counts.polls.failed.load() != 0) {
    problems.push_back(std::to_string(counts.polls.failed.load()) +
                       " well-formed requests unanswered");
  }
  // Both runs stop at the same wall time; where the incident had not ended
  // by then, the run that got further may show one state more.
  const std::size_t common = std::min(loaded.states.size(), unloaded.states.size());
  const bool same_states =
      std::equal(loaded.states.begin(), loaded.states.begin() + static_cast<std::ptrdiff_t>(common),
                 unloaded.states.begin()) &&
      (loaded.outcome.empty() || loaded.states.size() == unloaded.states.size());
  if (loaded.outcome != unloaded.outcome || !same_states) {
    problems.push_back("the incident went differently under load");
  }
  double p99_ratio = 0.0;
  if (unloaded.p99_us && loaded.p99_us && *unloaded.p99_us > 0.0) {
    p99_ratio = *loaded.p99_us / *unloaded.p99_us;
    if (p99_ratio > 1.0 + p99_tolerance)
      problems.push_back("the control thread's CPU time p99 per cycle rose beyond the tolerance");
  }
  const nlohmann::json report = {
      {"duration_s", duration_s},
      {"pollers", pollers},
      {"rate_hz", rate_hz},
      {"requests", counts.polls.requests.load()},
      {"answered", counts.polls.answered.load()},
      {"unanswered", counts.polls.failed.load()},
      {"malformed_sent", counts.malformed_sent.load()},
      {"half_open_closed_by_server", counts.half_open_closed_by_server.load()},
      {"unloaded", to_json(unloaded)},
      {"loaded", to_json(loaded)},
      {"cpu_p99_loaded_over_unloaded", p99_ratio},
      {"problems", problems},
  };
  std::cout << report.dump(1) << "\n";
  // Kept for a look where the run failed.
  if (problems.empty()) {
    std::error_code ignored;
    std::filesystem::remove_all(records, ignored);
    std::filesystem::remove(config, ignored);
  }
  return problems.empty() ? 0 : 1;
}
