// The live view in a real browser: firetrackd on the simulated world with
// the view on a port of the test's own, Debian's Chromium run headless by
// chromedriver and driven through the W3C WebDriver API. The page loads,
// the stream shows frames, and the state the page shows changes through
// a simulated incident; a screenshot is left in the build folder for a
// person to look at.

#include <arpa/inet.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <httplib.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "child_process.hpp"
#include "run_process.hpp"
#include "sim_daemon_config.hpp"

namespace firetrack::testing_support {
namespace {

using nlohmann::json;
using namespace std::chrono_literals;

const std::filesystem::path kSource(FIRETRACK_SOURCE_DIR);
const std::filesystem::path kChromium = "/usr/bin/chromium";
const std::filesystem::path kChromedriver = "/usr/bin/chromedriver";
// The simulated world's speed: the scan lasts about 4 s, the spraying
// about 3.5 s from 5 s on (paper_25_25), long enough to be seen by a page
// polling status.json and a test polling the page.
constexpr double kSimSpeed = 3.0;

void replace_once(std::string& text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
}

// config/sim.toml with its paths made absolute and its servers (the BMS
// and the live view) on ports of the test's own.
std::filesystem::path browser_config(int liveview_port) {
  std::ifstream in(kSource / "config" / "sim.toml");
  std::stringstream text;
  text << in.rdbuf();
  std::string config = text.str();
  const std::filesystem::path temp = std::filesystem::temp_directory_path();
  replace_once(config, "\"../scenarios/paper_45_45.toml\"",
               '"' + (kSource / "scenarios" / "paper_25_25.toml").string() + '"');
  replace_once(config, "\"../records/aim_map.json\"",
               '"' + (temp / "liveview-browser.aim_map.json").string() + '"');
  replace_once(config, "port = 1502", "port = " + std::to_string(free_port()));
  replace_once(config, "port = 8081", "port = " + std::to_string(liveview_port));
  const std::filesystem::path path = temp / "liveview-browser.toml";
  std::ofstream(path) << config;
  return path;
}

std::string base64_decoded(const std::string& text) {
  std::string bytes;
  unsigned buffer = 0;
  int bits = 0;
  for (const char c : text) {
    int value = -1;
    if (c >= 'A' && c <= 'Z') value = c - 'A';
    if (c >= 'a' && c <= 'z') value = c - 'a' + 26;
    if (c >= '0' && c <= '9') value = c - '0' + 52;
    if (c == '+') value = 62;
    if (c == '/') value = 63;
    if (value < 0) continue;  // padding, line breaks
    buffer = (buffer << 6) | static_cast<unsigned>(value);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      bytes.push_back(static_cast<char>((buffer >> bits) & 0xFF));
    }
  }
  return bytes;
}

// chromedriver's W3C WebDriver API, one session.
class WebDriver {
 public:
  explicit WebDriver(int port) : http_("127.0.0.1", port) {
    http_.set_connection_timeout(2, 0);
    http_.set_read_timeout(60, 0);  // a new session starts Chromium
  }
  ~WebDriver() {
    if (!session_.empty()) http_.Delete("/session/" + session_);  // Chromium quits
  }
  WebDriver(const WebDriver&) = delete;
  WebDriver& operator=(const WebDriver&) = delete;

  bool ready() {
    const httplib::Result result = http_.Get("/status");
    return result && result->status == 200 &&
           json::parse(result->body, nullptr, false).value("/value/ready"_json_pointer, false);
  }

  // Headless Chromium; "eager": navigation returns once the document is
  // parsed (the MJPEG image never finishes loading).
  std::string start_session() {
    const json capabilities = {
        {"capabilities",
         {{"alwaysMatch",
           {{"browserName", "chrome"},
            {"pageLoadStrategy", "eager"},
            {"goog:chromeOptions",
             {{"binary", kChromium.string()},
              {"args",
               {"--headless", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                "--window-size=1280,1200"}}}}}}}}};
    const json reply = command("POST", "/session", capabilities);
    session_ = reply.value("/value/sessionId"_json_pointer, std::string());
    return session_;
  }

  json navigate(const std::string& url) {
    return command("POST", "/session/" + session_ + "/url", {{"url", url}});
  }
  // The script's return value; an error reply's message where it failed.
  json execute(const std::string& script) {
    return command("POST", "/session/" + session_ + "/execute/sync",
                   {{"script", script}, {"args", json::array()}})
        .value("value", json());
  }
  std::string screenshot_png() {
    const json reply = command("GET", "/session/" + session_ + "/screenshot", nullptr);
    return base64_decoded(reply.value("value", std::string()));
  }

 private:
  json command(const std::string& method, const std::string& path, const json& body) {
    const httplib::Result result =
        method == "GET" ? http_.Get(path) : http_.Post(path, body.dump(), "application/json");
    if (!result) return {{"value", {{"error", "no answer from chromedriver"}}}};
    return json::parse(result->body, nullptr, false);
  }

  httplib::Client http_;
  std::string session_;
};

// status.json's count of frames sent to the one stream client; nullopt
// where there is not exactly one.
std::optional<std::uint64_t> frames_sent_to_the_stream(int port) {
  httplib::Client client("127.0.0.1", port);
  client.set_read_timeout(2, 0);
  const httplib::Result result = client.Get("/status.json");
  if (!result || result->status != 200) return std::nullopt;
  const json clients = json::parse(result->body).at("liveview").at("clients");
  if (clients.size() != 1) return std::nullopt;
  return clients.at(0).at("frames_sent").get<std::uint64_t>();
}

TEST(LiveViewInABrowser, ThePageLoadsTheStreamShowsFramesAndTheStateFollowsTheIncident) {
  for (const auto& program : {kChromium, kChromedriver}) {
    if (!std::filesystem::exists(program)) {
      GTEST_SKIP() << program << " is not installed (Debian packages chromium and "
                   << "chromium-driver; tools/install-deps.sh installs them)";
    }
  }
  const auto test_began = std::chrono::steady_clock::now();
  const int driver_port = free_port();
  ChildProcess chromedriver({kChromedriver.string(), "--port=" + std::to_string(driver_port)});
  std::optional<WebDriver> browser;
  browser.emplace(driver_port);
  bool driver_ready = false;
  for (int i = 0; i < 100 && !driver_ready; ++i) {
    driver_ready = browser->ready();
    if (!driver_ready) std::this_thread::sleep_for(100ms);
  }
  ASSERT_TRUE(driver_ready) << "chromedriver did not come up: " << chromedriver.standard_error();
  ASSERT_FALSE(browser->start_session().empty()) << "Chromium did not start";

  // The browser first, so that the page is open before the incident begins.
  const int view_port = free_port();
  const std::filesystem::path records =
      std::filesystem::temp_directory_path() / "liveview-browser-records";
  std::filesystem::remove_all(records);
  ChildProcess daemon({built_executable("firetrackd"), "--config",
                       browser_config(view_port).string(), "--sim-speed", std::to_string(kSimSpeed),
                       "--records", records.string()});
  const std::string view = "http://127.0.0.1:" + std::to_string(view_port) + "/";
  ASSERT_TRUE(daemon.wait_for_line("live view: " + view, 20s)) << daemon.standard_error();
  browser->navigate(view);

  // The page: its title and the elements the script fills.
  EXPECT_EQ(browser->execute("return document.title;"), "firetrack live view");
  EXPECT_EQ(browser->execute("return document.getElementById('map') !== null && "
                             "document.getElementById('timeline') !== null;"),
            true);

  // Watch the page: the state it shows, whether the image has a frame, the
  // timeline's rows.
  const std::string sample =
      "const stream = document.getElementById('stream');"
      "return {state: document.getElementById('state').textContent,"
      "        width: stream.naturalWidth, height: stream.naturalHeight,"
      "        landing: document.getElementById('landing').textContent,"
      "        rows: document.querySelectorAll('#timeline tbody tr').length};";
  std::vector<std::string> states;
  int stream_width = 0;
  int stream_height = 0;
  std::size_t timeline_rows_while_spraying = 0;
  std::optional<std::uint64_t> frames_first;
  std::optional<std::uint64_t> frames_later;
  auto frames_first_at = std::chrono::steady_clock::now();
  std::string screenshot;
  auto spraying_since = std::optional<std::chrono::steady_clock::time_point>();
  const auto until = std::chrono::steady_clock::now() + 40s;
  while (std::chrono::steady_clock::now() < until) {
    const json seen = browser->execute(sample);
    if (!seen.is_object() || !seen.contains("state")) {
      ADD_FAILURE() << "the page could not be read: " << seen.dump();
      break;
    }
    const std::string state = seen.at("state");
    if (states.empty() || states.back() != state) states.push_back(state);
    stream_width = std::max(stream_width, seen.at("width").get<int>());
    stream_height = std::max(stream_height, seen.at("height").get<int>());
    const auto now = std::chrono::steady_clock::now();
    if (stream_width > 0 && !frames_first) {
      frames_first = frames_sent_to_the_stream(view_port);
      frames_first_at = now;
    } else if (frames_first && !frames_later && now - frames_first_at > 1s) {
      frames_later = frames_sent_to_the_stream(view_port);
    }
    if (state == "spray_track") {
      if (!spraying_since) spraying_since = now;
      timeline_rows_while_spraying =
          std::max(timeline_rows_while_spraying, seen.at("rows").get<std::size_t>());
      // Once the jet has landed and been measured, so that the picture
      // shows the overlays and the landing points on the map.
      const auto spraying_for = now - *spraying_since;
      if (screenshot.empty() &&
          ((seen.at("landing") != "-" && spraying_for > 1s) || spraying_for > 2s)) {
        screenshot = browser->screenshot_png();
      }
    }
    const bool searched = std::find(states.begin(), states.end(), "scan") != states.end() ||
                          std::find(states.begin(), states.end(), "idle") != states.end();
    if (searched && spraying_since && !screenshot.empty() && frames_later) break;
    std::this_thread::sleep_for(150ms);
  }
  if (screenshot.empty()) screenshot = browser->screenshot_png();  // whatever it shows

  std::string seen_states;
  for (const std::string& state : states) seen_states += state + " ";
  const bool searched = std::find(states.begin(), states.end(), "scan") != states.end() ||
                        std::find(states.begin(), states.end(), "idle") != states.end();
  EXPECT_TRUE(searched) << "states shown: " << seen_states;
  EXPECT_NE(std::find(states.begin(), states.end(), "spray_track"), states.end())
      << "states shown: " << seen_states;
  EXPECT_GE(timeline_rows_while_spraying, 4u) << "idle->scan ... compensate->spray_track";
  EXPECT_EQ(stream_width, 640) << "the stream's frames are the camera's";
  EXPECT_EQ(stream_height, 360);
  ASSERT_TRUE(frames_first) << "status.json did not list the browser's stream";
  ASSERT_TRUE(frames_later);
  EXPECT_GT(*frames_later, *frames_first) << "frames keep going to the browser";

  const std::filesystem::path picture =
      std::filesystem::path(LIVEVIEW_BROWSER_OUTPUT_DIR) / "liveview-browser.png";
  {
    std::ofstream file(picture, std::ios::binary);
    file << screenshot;
    EXPECT_TRUE(file.flush()) << "cannot write " << picture;
  }
  // Left for a person to look at: it must really be there, whole.
  EXPECT_TRUE(std::filesystem::exists(picture));
  if (std::filesystem::exists(picture)) {
    EXPECT_EQ(std::filesystem::file_size(picture), screenshot.size());
  }
  std::cout << "live view screenshot: " << picture.string() << "\n";
  RecordProperty("screenshot", picture.string());
  EXPECT_EQ(screenshot.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_GT(screenshot.size(), 10000u);

  browser.reset();  // the session ends: Chromium quits
  chromedriver.send_signal(SIGTERM);
  EXPECT_TRUE(chromedriver.wait_for_exit(5s));
  daemon.send_signal(SIGTERM);
  const std::optional<int> status = daemon.wait_for_exit(5s);
  ASSERT_TRUE(status) << "firetrackd still running 5 s after SIGTERM";
  EXPECT_EQ(*status, 0) << daemon.standard_error();
  EXPECT_LT(std::chrono::steady_clock::now() - test_began, 60s);
}

}  // namespace
}  // namespace firetrack::testing_support
