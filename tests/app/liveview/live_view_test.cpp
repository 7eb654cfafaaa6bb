// The live view on a real Controller stepping the simulated world, seen
// from httplib clients: the token, the read-only routes, the client limit,
// the stream's frames, status.json after real cycles, and a busy encoder
// costing the control thread nothing but a dropped frame.

#include "firetrack/app/liveview/live_view.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <httplib.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <condition_variable>
#include <filesystem>
#include <mutex>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <thread>

#include "firetrack/app/wiring/device_factory.hpp"
#include "firetrack/app/wiring/geometry_model.hpp"

namespace firetrack::app::liveview {
namespace {

using ::testing::HasSubstr;
using namespace std::chrono_literals;

const std::filesystem::path kSource(FIRETRACK_SOURCE_DIR);
const std::string kToken = "live-view-test-token-0123456789";

FiretrackConfig simulated(const char* scenario) {
  FiretrackConfig config = load_config(kSource / "config" / "sim.toml");
  config.devices->sim.scenario = kSource / "scenarios" / scenario;
  config.devices->sim.speed = 0.0;
  config.liveview.enabled = true;
  config.liveview.port = 0;  // a free one
  config.liveview.stream_fps = 30.0;
  return config;
}

// The controller on the simulated world, as the daemon runs it, without
// the daemon's pacing: as fast as it runs.
struct SimulatedRobot {
  explicit SimulatedRobot(FiretrackConfig configuration)
      : config(std::move(configuration)),
        devices(config),
        model(config),
        controller(config.control, {model.localiser, model.aim_solver, model.jet},
                   devices.devices()) {}

  void cycle(LiveView& view) {
    controller.step();
    view.after_cycle(controller, status);
  }
  // Cycles until `done` or `limit` cycles; true where done.
  template <typename Done>
  bool cycle_until(LiveView& view, Done done, int limit = 20000) {
    for (int i = 0; i < limit; ++i) {
      if (done()) return true;
      cycle(view);
    }
    return done();
  }
  // Cycles for `duration` of wall time, so that the view copies a few.
  void cycle_for(LiveView& view, std::chrono::milliseconds duration) {
    const auto until = std::chrono::steady_clock::now() + duration;
    while (std::chrono::steady_clock::now() < until) {
      cycle(view);
      std::this_thread::sleep_for(2ms);
    }
  }

  FiretrackConfig config;
  DeviceSet devices;
  GeometryModel model;
  control::Controller controller;
  DaemonStatus status;
};

httplib::Client client_of(const LiveView& view) {
  httplib::Client client("127.0.0.1", view.port());
  client.set_connection_timeout(2, 0);
  client.set_read_timeout(5, 0);
  return client;
}

nlohmann::json status_of(const LiveView& view) {
  httplib::Client client = client_of(view);
  const httplib::Result result = client.Get("/status.json");
  if (!result || result->status != 200) return nullptr;
  return nlohmann::json::parse(result->body);
}

// A stream read by a thread of its own until the server closes it.
class StreamReader {
 public:
  StreamReader(int port, std::string path = "/stream.mjpg")
      : thread_([this, port, path] {
          httplib::Client client("127.0.0.1", port);
          client.set_read_timeout(10, 0);
          client.Get(
              path,
              [this](const httplib::Response& response) {
                status_ = response.status;
                content_type_ = response.get_header_value("Content-Type");
                return true;
              },
              [this](const char* data, std::size_t size) {
                std::lock_guard<std::mutex> lock(mutex_);
                received_.append(data, size);
                return received_.size() < (8u << 20);
              });
          finished_ = true;
        }) {}
  ~StreamReader() {
    if (thread_.joinable()) thread_.join();
  }
  void join() { thread_.join(); }
  std::string received() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return received_;
  }
  int status() const { return status_; }
  std::string content_type() const { return content_type_; }
  bool finished() const { return finished_; }

 private:
  mutable std::mutex mutex_;
  std::string received_;
  std::atomic<int> status_{0};
  std::string content_type_;
  std::atomic<bool> finished_{false};
  std::thread thread_;
};

template <typename Condition>
bool eventually(Condition condition, std::chrono::milliseconds deadline = 5s) {
  const auto until = std::chrono::steady_clock::now() + deadline;
  while (std::chrono::steady_clock::now() < until) {
    if (condition()) return true;
    std::this_thread::sleep_for(5ms);
  }
  return condition();
}

void stop(LiveView& view, const SimulatedRobot& robot) {
  view.stopping(robot.controller, std::chrono::steady_clock::now() + 600ms);
}

TEST(LiveView, ATokenIsRequiredAsQueryOrBearer) {
  FiretrackConfig config = simulated("paper_25_25.toml");
  config.liveview.token = kToken;
  SimulatedRobot robot(config);
  LiveView view(robot.config);
  ASSERT_TRUE(view.serving());
  robot.cycle_for(view, 100ms);
  httplib::Client client = client_of(view);

  for (const char* path : {"/", "/status.json", "/stream.mjpg", "/nowhere"}) {
    const httplib::Result without = client.Get(path);
    ASSERT_TRUE(without) << path;
    EXPECT_EQ(without->status, 401) << path;
    EXPECT_THAT(without->get_header_value("WWW-Authenticate"), HasSubstr("Bearer"));
  }
  EXPECT_EQ(client.Get("/status.json?token=wrong-token-0123456789abcd")->status, 401);
  EXPECT_EQ(client.Get(("/status.json?token=" + kToken + "x").c_str())->status, 401);
  EXPECT_EQ(client.Get("/status.json", {{"Authorization", "Bearer nope"}})->status, 401);

  const httplib::Result by_query = client.Get(("/status.json?token=" + kToken).c_str());
  ASSERT_TRUE(by_query);
  EXPECT_EQ(by_query->status, 200);
  EXPECT_EQ(by_query->get_header_value("Content-Type"), "application/json");
  const httplib::Result by_bearer =
      client.Get("/status.json", {{"Authorization", "Bearer " + kToken}});
  ASSERT_TRUE(by_bearer);
  EXPECT_EQ(by_bearer->status, 200);
  const httplib::Result page = client.Get(("/?token=" + kToken).c_str());
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_THAT(page->get_header_value("Content-Type"), HasSubstr("text/html"));
  EXPECT_THAT(page->body, HasSubstr("stream.mjpg"));
  EXPECT_THAT(page->body, HasSubstr("id=\"state\""));
  // The page passes the token on to the stream and to status.json.
  EXPECT_THAT(page->body, HasSubstr("\"?token=\" + encodeURIComponent(token)"));
  EXPECT_EQ(client.Get("/nowhere", {{"Authorization", "Bearer " + kToken}})->status, 404);
  stop(view, robot);
}

TEST(LiveView, ItCanChangeNothing) {
  SimulatedRobot robot(simulated("paper_25_25.toml"));
  LiveView view(robot.config);
  ASSERT_TRUE(view.serving());
  httplib::Client client = client_of(view);
  const httplib::Result post = client.Post("/", "reset=1", "application/x-www-form-urlencoded");
  ASSERT_TRUE(post);
  EXPECT_EQ(post->status, 405);
  EXPECT_EQ(post->get_header_value("Allow"), "GET, HEAD");
  EXPECT_EQ(client.Post("/status.json", "{}", "application/json")->status, 405);
  EXPECT_EQ(client.Put("/status.json", "{}", "application/json")->status, 405);
  EXPECT_EQ(client.Patch("/status.json", "{}", "application/json")->status, 405);
  EXPECT_EQ(client.Delete("/stream.mjpg")->status, 405);
  EXPECT_EQ(client.Options("/")->status, 405);
  const httplib::Result missing = client.Get("/reset");
  ASSERT_TRUE(missing);
  EXPECT_EQ(missing->status, 404);
  EXPECT_EQ(client.Get("/status.json/../config")->status, 404);
  EXPECT_EQ(client.Get("/")->status, 200);
  EXPECT_EQ(client.Head("/status.json")->status, 200);
  // Without a token, only requests addressed to loopback (DNS rebinding).
  EXPECT_EQ(client.Get("/status.json", {{"Host", "attacker.example"}})->status, 403);
  EXPECT_EQ(client.Get("/status.json", {{"Host", "localhost:8081"}})->status, 200);
  // The page and status.json go stale nowhere: never cached.
  EXPECT_EQ(client.Get("/")->get_header_value("Cache-Control"), "no-store");
  stop(view, robot);
}

TEST(LiveView, AtMostMaxClientsStreamsTheNextGets503) {
  FiretrackConfig config = simulated("paper_25_25.toml");
  config.liveview.max_clients = 2;
  SimulatedRobot robot(config);
  LiveView view(robot.config);
  ASSERT_TRUE(view.serving());
  {
    StreamReader first(view.port());
    StreamReader second(view.port());
    ASSERT_TRUE(eventually([&] { return view.counts().stream_clients == 2; }));
    httplib::Client client = client_of(view);
    const httplib::Result third = client.Get("/stream.mjpg");
    ASSERT_TRUE(third);
    EXPECT_EQ(third->status, 503);
    EXPECT_THAT(third->body, HasSubstr("max_clients"));
    EXPECT_EQ(status_of(view).at("liveview").at("stream_clients"), 2);
    // Stopping ends the open streams rather than waiting for their clients
    // to leave: by its return no stream is open. Judged by the view's own
    // count, not by a stopwatch (the deadline is generous so that a slow
    // machine cannot fail it; a stopping that waited for the clients would
    // still fail, as these readers never leave on their own).
    view.stopping(robot.controller, std::chrono::steady_clock::now() + 5s);
    EXPECT_EQ(view.counts().stream_clients, 0u);
    first.join();
    second.join();
    EXPECT_EQ(first.status(), 200);
    EXPECT_EQ(second.status(), 200);
  }
}

TEST(LiveView, TheStreamSendsJpegFramesOfTheCamera) {
  SimulatedRobot robot(simulated("paper_25_25.toml"));
  LiveView view(robot.config);
  ASSERT_TRUE(view.serving());
  StreamReader reader(view.port());
  ASSERT_TRUE(eventually([&] { return view.counts().stream_clients == 1; }));
  const auto until = std::chrono::steady_clock::now() + 10s;
  while (view.counts().frames_encoded < 5 && std::chrono::steady_clock::now() < until) {
    robot.cycle_for(view, 20ms);
  }
  ASSERT_GE(view.counts().frames_encoded, 5u);
  ASSERT_TRUE(eventually(
      [&] { return reader.received().find("--firetrackframe", 10) != std::string::npos; }));
  EXPECT_THAT(reader.content_type(), HasSubstr("multipart/x-mixed-replace; boundary="));
  const std::string received = reader.received();
  ASSERT_EQ(received.rfind("--firetrackframe\r\nContent-Type: image/jpeg\r\nContent-Length: ", 0),
            0u);
  const std::size_t length_at = received.find("Content-Length: ") + 16;
  const std::size_t length = std::stoul(received.substr(length_at));
  const std::size_t jpeg_at = received.find("\r\n\r\n") + 4;
  ASSERT_GE(received.size(), jpeg_at + length);
  const std::vector<unsigned char> jpeg(
      received.begin() + static_cast<std::ptrdiff_t>(jpeg_at),
      received.begin() + static_cast<std::ptrdiff_t>(jpeg_at + length));
  const cv::Mat image = cv::imdecode(jpeg, cv::IMREAD_COLOR);
  ASSERT_FALSE(image.empty());
  EXPECT_EQ(image.cols, robot.config.camera.width_px);
  EXPECT_EQ(image.rows, robot.config.camera.height_px);
  const nlohmann::json status = status_of(view);
  ASSERT_EQ(status.at("liveview").at("clients").size(), 1u);
  EXPECT_GE(status.at("liveview").at("clients").at(0).at("frames_sent").get<int>(), 1);
  EXPECT_EQ(status.at("frame").at("width_px"), robot.config.camera.width_px);
  stop(view, robot);
  reader.join();
}

TEST(LiveView, StatusJsonAfterCyclesOfARealController) {
  // A fire hard to put out: the water is still on it when the test looks.
  SimulatedRobot robot(simulated("fault_estop.toml"));
  LiveView view(robot.config);
  ASSERT_TRUE(view.serving());
  ASSERT_TRUE(robot.cycle_until(view, [&] {
    return robot.controller.state() == control::SupervisorState::spray_track &&
           robot.controller.status().landing_m.has_value();
  }));
  robot.cycle_for(view, 300ms);
  ASSERT_EQ(robot.controller.state(), control::SupervisorState::spray_track);
  nlohmann::json status;
  ASSERT_TRUE(eventually([&] {
    status = status_of(view);
    return status.is_object() && status.at("state") == "spray_track";
  }));
  EXPECT_EQ(status.at("alarm"), true);
  EXPECT_EQ(status.at("valve_open"), true);
  EXPECT_EQ(status.at("water_flow"), true);
  EXPECT_EQ(status.at("estop"), false);
  EXPECT_TRUE(status.at("fault").is_null());
  EXPECT_EQ(status.at("controller").at("illegal_transitions"), 0);
  EXPECT_NEAR(status.at("joints_deg").at("azimuth").get<double>(), 45.0, 3.0);
  EXPECT_GT(status.at("joints_deg").at("elevation").get<double>(), 30.0);
  ASSERT_EQ(status.at("fires").size(), 1u);
  EXPECT_NEAR(status.at("fires").at(0).at("x_m").get<double>(), 25.0, 1.5);
  EXPECT_NEAR(status.at("fires").at(0).at("y_m").get<double>(), 25.0, 1.5);
  EXPECT_EQ(status.at("fires").at(0).at("water"), true);
  EXPECT_NEAR(status.at("target_m").at(0).get<double>(), 25.0, 1.5);
  EXPECT_TRUE(status.at("landing_m").is_array());
  EXPECT_GE(status.at("landing_history_m").size(), 1u);
  EXPECT_DOUBLE_EQ(status.at("site").at("monitoring_radius_m").get<double>(),
                   robot.config.limits.monitoring_radius_m);
  EXPECT_TRUE(status.at("frame").is_null()) << "no pixels are copied while nobody watches";
  // The incident's timeline, in order, from the alarm.
  const nlohmann::json& timeline = status.at("timeline");
  std::vector<std::string> reasons;
  for (const nlohmann::json& entry : timeline) reasons.push_back(entry.at("reason"));
  EXPECT_THAT(reasons, ::testing::ElementsAre("alarm_raised", "flame_candidate", "fire_confirmed",
                                              "water_confirmed"));
  EXPECT_EQ(timeline.at(0).at("from"), "idle");
  EXPECT_EQ(timeline.at(0).at("to"), "scan");
  EXPECT_DOUBLE_EQ(timeline.at(0).at("t_s").get<double>(), 0.0);
  EXPECT_EQ(timeline.back().at("to"), "spray_track");
  EXPECT_GT(timeline.back().at("t_s").get<double>(), 1.0);
  EXPECT_THAT(timeline.at(2).at("detail").get<std::string>(), HasSubstr("fire at"));
  const nlohmann::json& live = status.at("liveview");
  EXPECT_GE(live.at("copies_posted").get<int>(), 2);
  EXPECT_EQ(live.at("stream_clients"), 0);
  EXPECT_TRUE(live.contains("frames_dropped"));
  stop(view, robot);
}

TEST(LiveView, ABusyEncoderCostsTheControlThreadADroppedFrameNotAWait) {
  std::mutex mutex;
  std::condition_variable changed;
  bool encoder_holding = false;
  bool released = false;
  bool hold_ended = false;
  LiveViewSeams seams;
  seams.before_encode = [&] {
    std::unique_lock<std::mutex> lock(mutex);
    if (hold_ended) return;
    encoder_holding = true;
    changed.notify_all();
    // Held until released; 3 s at most, so that a blocked control thread
    // fails the test instead of hanging it.
    changed.wait_for(lock, 3s, [&] { return released; });
    hold_ended = true;
  };
  SimulatedRobot robot(simulated("paper_25_25.toml"));
  LiveView view(robot.config, seams);
  ASSERT_TRUE(view.serving());
  StreamReader reader(view.port());
  ASSERT_TRUE(eventually([&] { return view.counts().stream_clients == 1; }));
  robot.cycle_until(view, [&] {
    std::lock_guard<std::mutex> lock(mutex);
    return encoder_holding;
  });
  const std::uint64_t dropped_before = view.counts().frames_dropped;
  for (int i = 0; i < 3; ++i) {
    robot.controller.step();
    std::this_thread::sleep_for(40ms);  // past the copy period (30 fps)
    view.after_cycle(robot.controller, robot.status);
    // Returned while the encoder still holds its frame: the cycle did not
    // wait for it (no stopwatch: a wait would have lasted until the hold's
    // end, which only the release below or its 3 s limit brings).
    std::lock_guard<std::mutex> lock(mutex);
    EXPECT_FALSE(hold_ended) << "after_cycle waited for the busy encoder";
  }
  EXPECT_EQ(view.counts().frames_dropped, dropped_before + 3);
  {
    std::lock_guard<std::mutex> lock(mutex);
    released = true;
  }
  changed.notify_all();
  const std::uint64_t encoded_before = view.counts().frames_encoded;
  const auto until = std::chrono::steady_clock::now() + 5s;
  while (view.counts().frames_encoded <= encoded_before &&
         std::chrono::steady_clock::now() < until) {
    robot.cycle_for(view, 20ms);
  }
  EXPECT_GT(view.counts().frames_encoded, encoded_before) << "encoding resumes once free";
  stop(view, robot);
  reader.join();
}

TEST(LiveView, APortInUseLeavesItOffAndTheLoopUnharmed) {
  FiretrackConfig config = simulated("paper_25_25.toml");
  SimulatedRobot robot(config);
  LiveView first(robot.config);
  ASSERT_TRUE(first.serving());
  config.liveview.port = first.port();
  LiveView second(config);
  EXPECT_FALSE(second.serving());
  EXPECT_EQ(second.port(), 0);
  robot.cycle(second);  // a no-op
  second.stopping(robot.controller, std::chrono::steady_clock::now());
  stop(first, robot);
}

TEST(LiveView, DisabledItStartsNothing) {
  FiretrackConfig config = simulated("paper_25_25.toml");
  config.liveview.enabled = false;
  SimulatedRobot robot(config);
  LiveView view(robot.config);
  EXPECT_FALSE(view.serving());
  robot.cycle(view);
  EXPECT_EQ(view.counts().copies_posted, 0u);
}

}  // namespace
}  // namespace firetrack::app::liveview
