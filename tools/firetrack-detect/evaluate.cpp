// firetrack-detect evaluate: draws frames of the world's jet, each its own
// world (robot height, joints, water, wind, ground, sun, fire and objects
// near the landing, camera and its chain), runs the landing detector on each
// and scores it against the world's truth.

#include "evaluate.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <opencv2/imgcodecs.hpp>
#include <optional>
#include <random>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "evaluate_draws.hpp"
#include "evaluate_reference.hpp"
#include "firetrack/common/statistics.hpp"
#include "firetrack/sim/still_jet_frame.hpp"
#include "firetrack/vision/landing_detector.hpp"
#include "landing_status_name.hpp"

namespace firetrack::tools {
namespace {

using nlohmann::json;

constexpr double kRadPerDeg = std::numbers::pi / 180.0;

// The installation as config/sim.toml describes it: the camera 0.3 m below
// the outlet, looking 16 degrees lower than the nozzle.
geometry::RobotGeometry believed_robot(double height_m) {
  geometry::RobotGeometry robot;
  robot.height_m = height_m;
  robot.link_m = 0.6;
  robot.camera_mount.offset_m = Eigen::Vector3d(0.0, 0.3, 0.0);
  robot.camera_mount.pitch_deg = -16.0;
  return robot;
}

// Joint 2 for the wanted range in this world (the world's own flight, so
// that the frame's range is what was drawn): the first bracket of a scan
// from 10 to 115 degrees, then bisection; the farthest reach where the
// range is beyond it.
double elevation_for_range(sim::StillJetScene scene, double theta1_deg, double wanted_m) {
  auto range_at = [&](double theta2_deg) {
    scene.joints = {theta1_deg, theta2_deg};
    const auto landing = sim::still_jet_landing_m(scene);
    return landing ? landing->norm() : 0.0;
  };
  double low = 10.0;
  double low_range = range_at(low);
  double best = low;
  double best_range = low_range;
  for (double high = 15.0; high <= 115.0; high += 5.0) {
    const double high_range = range_at(high);
    if (high_range > best_range) {
      best = high;
      best_range = high_range;
    }
    if (low_range <= wanted_m && high_range >= wanted_m) {
      for (int i = 0; i < 14; ++i) {
        const double middle = 0.5 * (low + high);
        (range_at(middle) < wanted_m ? low : high) = middle;
      }
      return 0.5 * (low + high);
    }
    low = high;
    low_range = high_range;
  }
  return best;
}

// One frame's world, drawn; `record` gets every draw for the JSON.
sim::StillJetScene draw_scene(const EvaluateOptions& options, int index, json& record) {
  Draws draw(options.seed, static_cast<std::uint64_t>(index));
  sim::StillJetScene scene;
  sim::Scenario& world = scene.scenario;
  world.seed = draw.bits() >> 1;

  // Where the robot stands and where it points: 10 to 30 m up, the jet
  // from steeply down to well above the horizontal line of sight.
  const double height_m = draw.uniform(10.0, 30.0);
  scene.believed_robot = believed_robot(height_m);
  world.robot.height_m = height_m;
  world.robot.theta1_zero_error_deg = draw.uniform(-0.3, 0.3);
  world.robot.theta2_zero_error_deg = draw.uniform(-0.3, 0.3);
  const double theta1_deg = draw.uniform(-180.0, 180.0);
  // The range: uniform over the area from 8 to 65 m (the monitoring radius
  // of config/sim.toml), as the campaign draws its fires.
  const double wanted_range_m = std::sqrt(draw.uniform(8.0 * 8.0, 65.0 * 65.0));

  // The camera: its field, its noise and lens, how it sits.
  sim::ScenarioCamera& camera = world.camera;
  camera.width = options.width_px;
  camera.height = options.height_px;
  // One of eight lenses (fields 45 to 70 degrees, barrel and pincushion):
  // a lens's rays take longer to build than a frame to draw.
  constexpr std::array<std::array<double, 3>, 8> kLenses{{{45.0, -0.03, 0.0},
                                                          {50.0, 0.02, 0.0},
                                                          {55.0, 0.0, 0.0},
                                                          {59.8, -0.05, 0.01},
                                                          {59.8, 0.0, 0.0},
                                                          {63.0, 0.04, -0.01},
                                                          {66.0, -0.02, 0.0},
                                                          {70.0, 0.01, 0.0}}};
  const auto& lens = kLenses[static_cast<std::size_t>(draw.uniform(0.0, 8.0)) % kLenses.size()];
  camera.hfov_deg = lens[0];
  camera.distortion = {lens[1], lens[2], 0.0, 0.0, 0.0};
  camera.noise_sigma = draw.uniform(1.0, 5.0);
  for (double& error : camera.mount_error_deg) error = draw.uniform(-0.5, 0.5);

  // The water and the wind (held for the flight).
  sim::ScenarioWater& water = world.water;
  water.pressure_mpa = draw.uniform(0.5, 1.0);
  water.nozzle_diameter_mm = draw.uniform(22.0, 38.0);
  water.drag_scale = draw.uniform(0.6, 1.6);
  water.droplet_median_mm = draw.uniform(1.5, 4.0);
  water.misalignment_deg = {draw.uniform(-0.3, 0.3), draw.uniform(-0.3, 0.3)};
  const double wind_speed_mps = draw.uniform(0.0, 8.0);
  const double wind_to_rad = draw.uniform(0.0, 2.0 * std::numbers::pi);
  world.wind.mean_mps = {wind_speed_mps * std::cos(wind_to_rad),
                         wind_speed_mps * std::sin(wind_to_rad)};
  scene.water_on = !draw.chance(0.2);
  scene.joints = {theta1_deg, elevation_for_range(scene, theta1_deg, wanted_range_m)};

  // Ground and light.
  sim::RenderSettings& render = scene.render;
  render.size = cv::Size(camera.width, camera.height);
  render.noise_sigma = camera.noise_sigma;
  render.visible_ground_level = draw.uniform(55.0, 150.0);
  render.seed = world.seed;
  render.footprint_splash = true;
  render.sun.azimuth_deg = draw.uniform(0.0, 360.0);
  render.sun.elevation_deg = draw.uniform(8.0, 70.0);
  render.sun.direct_share = draw.chance(0.25) ? 0.0 : draw.uniform(0.3, 0.9);

  // The camera chain.
  sim::CameraChain& chain = render.chain;
  chain.auto_exposure = draw.chance(0.8);
  chain.exposure_ms = draw.uniform(1.0, 20.0);
  chain.row_time_us = draw.chance(0.7) ? draw.uniform(10.0, 40.0) : 0.0;
  chain.jpeg_quality = draw.chance(0.85) ? static_cast<int>(draw.uniform(50.0, 96.0)) : 0;
  const bool moving = draw.chance(0.3);
  scene.theta1_speed_dps = moving ? draw.uniform(-12.0, 12.0) : 0.0;
  scene.theta2_speed_dps = moving ? draw.uniform(-6.0, 6.0) : 0.0;

  // What lies about the landing: a fire near it in most frames (the water
  // is aimed at one), objects further off. Placed about the wanted range in
  // the joint's azimuth, not the flight's landing.
  const double azimuth_rad = scene.joints.theta1_deg * kRadPerDeg;
  const double aim_range_m = wanted_range_m;
  const Eigen::Vector2d aim_m =
      aim_range_m * Eigen::Vector2d(std::cos(azimuth_rad), std::sin(azimuth_rad));
  json objects = json::array();
  if (draw.chance(0.6)) {
    sim::RenderedFire fire;
    const double offset_m = draw.uniform(0.0, 0.1) * aim_range_m;
    const double angle_rad = draw.uniform(0.0, 2.0 * std::numbers::pi);
    fire.ground_m = aim_m + offset_m * Eigen::Vector2d(std::cos(angle_rad), std::sin(angle_rad));
    fire.diameter_m = draw.uniform(0.3, 2.5);
    fire.flame_height_m = draw.uniform(0.6, 2.5);
    fire.intensity = draw.uniform(0.4, 1.0);
    fire.index = 0;
    scene.fires.push_back(fire);
    objects.push_back({{"kind", "fire"},
                       {"ground_m", {fire.ground_m.x(), fire.ground_m.y()}},
                       {"diameter_m", fire.diameter_m}});
  }
  const int count = static_cast<int>(draw.uniform(0.0, 3.0));
  for (int k = 0; k < count; ++k) {
    sim::ScenarioDistractor object;
    const double pick = draw.uniform(0.0, 4.0);
    object.kind = pick < 1.0   ? sim::DistractorKind::sun_glare
                  : pick < 2.0 ? sim::DistractorKind::white_shirt
                  : pick < 3.0 ? sim::DistractorKind::car
                               : sim::DistractorKind::puddle;
    const double offset_m = draw.uniform(0.15, 0.6) * aim_range_m;
    const double angle_rad = draw.uniform(0.0, 2.0 * std::numbers::pi);
    const Eigen::Vector2d at_m =
        aim_m + offset_m * Eigen::Vector2d(std::cos(angle_rad), std::sin(angle_rad));
    object.x_m = at_m.x();
    object.y_m = at_m.y();
    object.size_m = object.kind == sim::DistractorKind::car           ? draw.uniform(3.5, 5.0)
                    : object.kind == sim::DistractorKind::white_shirt ? draw.uniform(1.6, 1.9)
                                                                      : draw.uniform(0.8, 3.0);
    world.distractors.push_back(object);
    objects.push_back({{"kind", std::string(sim::name(object.kind))},
                       {"ground_m", {object.x_m, object.y_m}},
                       {"size_m", object.size_m}});
  }

  record["draw"] = {{"height_m", height_m},
                    {"joints_deg", {scene.joints.theta1_deg, scene.joints.theta2_deg}},
                    {"wanted_range_m", wanted_range_m},
                    {"hfov_deg", camera.hfov_deg},
                    {"noise_sigma", camera.noise_sigma},
                    {"pressure_mpa", water.pressure_mpa},
                    {"nozzle_diameter_mm", water.nozzle_diameter_mm},
                    {"drag_scale", water.drag_scale},
                    {"wind_mps", {world.wind.mean_mps[0], world.wind.mean_mps[1]}},
                    {"water_on", scene.water_on},
                    {"ground_level", render.visible_ground_level},
                    {"sun",
                     {{"azimuth_deg", render.sun.azimuth_deg},
                      {"elevation_deg", render.sun.elevation_deg},
                      {"direct_share", render.sun.direct_share}}},
                    {"chain",
                     {{"auto_exposure", chain.auto_exposure},
                      {"exposure_ms", chain.exposure_ms},
                      {"row_time_us", chain.row_time_us},
                      {"jpeg_quality", chain.jpeg_quality},
                      {"joint_speeds_dps", {scene.theta1_speed_dps, scene.theta2_speed_dps}}}},
                    {"objects", objects}};
  return scene;
}

bool inside(const Eigen::Vector2d& p, cv::Size size) {
  return p.x() >= 0.0 && p.y() >= 0.0 && p.x() <= size.width - 1.0 && p.y() <= size.height - 1.0;
}

json maybe(const std::optional<double>& value) { return value ? json(*value) : json(nullptr); }

std::string percent(double share) {
  std::ostringstream text;
  text << std::fixed << std::setprecision(1) << 100.0 * share << " %";
  return text.str();
}

// One way of finding the landing, scored over the frames.
class MethodScore {
 public:
  // Counts one frame of `kind`; returns its result for the JSON (with its
  // error where the landing is in view and found).
  json count(const std::string& kind, const vision::JetDetection& detection,
             const std::optional<Eigen::Vector2d>& truth_px) {
    json result = {{"jet_found", detection.jet_found},
                   {"found", detection.found},
                   {"status", status_name(detection.status)},
                   {"confidence", detection.confidence},
                   {"landing_px", {detection.landing_px.x, detection.landing_px.y}},
                   {"out_of_view", detection.landing_out_of_view}};
    if (kind == "no_water") {
      dry_jets_ += detection.jet_found ? 1 : 0;
      dry_landings_ += detection.found ? 1 : 0;
    } else if (kind == "in_view" && truth_px) {
      ++statuses_[status_name(detection.status)];
      if (detection.found) {
        const double error = std::hypot(detection.landing_px.x - truth_px->x(),
                                        detection.landing_px.y - truth_px->y());
        errors_px_.push_back(error);
        result["error_px"] = error;
      }
    } else if (kind == "out_of_view") {
      out_landings_ += detection.found ? 1 : 0;
      out_reported_ += detection.landing_out_of_view ? 1 : 0;
    }
    return result;
  }

  json summary(int in_view, int out_of_view, int dry, double height) const {
    const auto median = firetrack::median(errors_px_);
    const auto p90 = firetrack::percentile(errors_px_, 0.9);
    const int found = static_cast<int>(errors_px_.size());
    const double rate = in_view > 0 ? static_cast<double>(found) / in_view : 0.0;
    return {
        {"in_view",
         {{"frames", in_view},
          {"found", found},
          {"found_rate", rate},
          {"median_error_px", maybe(median)},
          {"p90_error_px", maybe(p90)},
          {"median_error_height_share", median ? json(*median / height) : json(nullptr)},
          {"p90_error_height_share", p90 ? json(*p90 / height) : json(nullptr)},
          {"status", statuses_}}},
        {"out_of_view",
         {{"frames", out_of_view},
          {"reported_out_of_view", out_reported_},
          {"landings_reported", out_landings_}}},
        {"no_water",
         {{"frames", dry}, {"jets_reported", dry_jets_}, {"landings_reported", dry_landings_}}}};
  }

  void print(int in_view, int out_of_view, int dry, double height) const {
    const auto median = firetrack::median(errors_px_);
    const auto p90 = firetrack::percentile(errors_px_, 0.9);
    const int found = static_cast<int>(errors_px_.size());
    const double rate = in_view > 0 ? static_cast<double>(found) / in_view : 0.0;
    std::cout << "  landing in view: " << in_view << " frames, found " << found << " ("
              << percent(rate) << ")";
    if (median && p90) {
      std::cout << ", error median " << std::fixed << std::setprecision(1) << *median << " px ("
                << percent(*median / height) << " of the height), p90 " << *p90 << " px ("
                << percent(*p90 / height) << ")";
    }
    std::cout << "\n  not found, by status:";
    for (const auto& [status, frames] : statuses_) {
      if (status != "landed") std::cout << " " << status << " " << frames;
    }
    std::cout << "\n  landing out of view: " << out_of_view << " frames, " << out_reported_
              << " reported out of view, " << out_landings_ << " landings reported\n"
              << "  no water: " << dry << " frames, " << dry_jets_ << " jets reported, "
              << dry_landings_ << " landings reported\n";
  }

 private:
  std::vector<double> errors_px_;
  std::map<std::string, int> statuses_;
  int out_landings_ = 0, out_reported_ = 0, dry_jets_ = 0, dry_landings_ = 0;
};

}  // namespace

int run_evaluate(const EvaluateOptions& options) {
  if (options.frames < 1) throw std::invalid_argument("--frames must be at least 1");
  if (options.reference_frames < 0) {
    throw std::invalid_argument("--reference-frames must be 0 (off) or more");
  }
  if (!options.save_folder.empty()) std::filesystem::create_directories(options.save_folder);
  const cv::Size size(options.width_px, options.height_px);
  const bool with_reference = options.reference_frames > 0;
  vision::LandingPointDetector detector({}, size);
  vision::JetDetection detection;
  sim::StillJetRenderer renderer;
  cv::Mat frame;

  // The single image alone; by change against the water-off reference
  // alone; and as the controller does: the reference, else the single image.
  MethodScore single, by_reference, controller;
  int in_view = 0, out_of_view = 0, dry = 0, unseen = 0;
  std::vector<double> detect_cpu_ms_all;
  json records = json::array();
  for (int index = 0; index < options.frames; ++index) {
    json record = {{"index", index}};
    const sim::StillJetScene scene = draw_scene(options, index, record);
    const sim::StillJetTruth truth =
        renderer.render(scene, static_cast<std::uint64_t>(index), frame);
    std::string kind;
    if (!truth.nozzle_px) {
      kind = "jet_not_in_view";  // nothing of its path in view: no nozzle to start from
      ++unseen;
    } else {
      // Inside the frame, as the controller's projected entry point is.
      const cv::Point2d nozzle(std::clamp(truth.nozzle_px->x(), 0.0, size.width - 1.0),
                               std::clamp(truth.nozzle_px->y(), 0.0, size.height - 1.0));
      // The detector's CPU time on this frame (the process's, so that any
      // thread OpenCV hands work to counts; on a loaded machine it stays
      // what one core spent, where wall time does not).
      const std::clock_t before = std::clock();
      detector.detect(frame, nozzle, detection);
      const double detect_cpu_ms =
          1000.0 * static_cast<double>(std::clock() - before) / CLOCKS_PER_SEC;
      detect_cpu_ms_all.push_back(detect_cpu_ms);
      record["detect_cpu_ms"] = detect_cpu_ms;
      record["nozzle_px"] = {nozzle.x, nozzle.y};
      if (!truth.water) {
        kind = "no_water";
        ++dry;
      } else if (truth.landing_px && inside(*truth.landing_px, size)) {
        kind = "in_view";
        ++in_view;
        record["truth_px"] = {truth.landing_px->x(), truth.landing_px->y()};
      } else {
        kind = "out_of_view";
        ++out_of_view;
      }
      const std::optional<Eigen::Vector2d> truth_px =
          kind == "in_view" ? truth.landing_px : std::nullopt;
      record["result"] = single.count(kind, detection, truth_px);
      if (const auto error = record["result"].find("error_px"); error != record["result"].end()) {
        record["error_px"] = *error;
      }
      if (with_reference) {
        const ReferenceJudgement judged =
            judge_by_reference(scene, options.reference_frames, options.seed,
                               static_cast<std::uint64_t>(index), frame, nozzle, renderer);
        json by_change = by_reference.count(kind, judged.detection, truth_px);
        by_change["reference_valid"] = judged.reference_valid;
        record["reference"] = std::move(by_change);
        // The controller judges the single image where the change found no
        // landing (src/control/mission.cpp, observe_landing).
        const bool by_change_found = judged.reference_valid && judged.detection.found;
        json as_controller =
            controller.count(kind, by_change_found ? judged.detection : detection, truth_px);
        as_controller["method"] = by_change_found ? "water_off_reference" : "single_image";
        record["controller"] = std::move(as_controller);
      }
    }
    record["kind"] = kind;
    record["range_m"] = truth.range_m;
    if (!options.save_folder.empty()) {
      std::ostringstream name;
      name << "frame-" << std::setw(4) << std::setfill('0') << index;
      cv::imwrite(options.save_folder + "/" + name.str() + ".png", frame);
      std::ofstream(options.save_folder + "/" + name.str() + ".json") << record.dump(1) << '\n';
    }
    records.push_back(std::move(record));
  }

  const double height = static_cast<double>(options.height_px);
  json summary = single.summary(in_view, out_of_view, dry, height);
  summary["jet_not_in_view"] = unseen;
  const auto cpu_median = firetrack::median(detect_cpu_ms_all);
  const auto cpu_p90 = firetrack::percentile(detect_cpu_ms_all, 0.9);
  const double cpu_max = detect_cpu_ms_all.empty() ? 0.0
                                                   : *std::max_element(detect_cpu_ms_all.begin(),
                                                                       detect_cpu_ms_all.end());
  summary["single_image_detect_cpu_ms"] = {
      {"median", maybe(cpu_median)}, {"p90", maybe(cpu_p90)}, {"max", cpu_max}};
  if (with_reference) {
    summary["reference"] = by_reference.summary(in_view, out_of_view, dry, height);
    summary["reference"]["frames_kept"] = options.reference_frames;
    summary["controller"] = controller.summary(in_view, out_of_view, dry, height);
  }
  if (options.json) {
    std::cout << json{{"seed", options.seed},
                      {"frames", options.frames},
                      {"size_px", {options.width_px, options.height_px}},
                      {"reference_frames", options.reference_frames},
                      {"summary", summary},
                      {"per_frame", records}}
                     .dump()
              << '\n';
    return 0;
  }
  std::cout << "firetrack-detect evaluate: " << options.frames << " frames, seed " << options.seed
            << ", " << options.width_px << "x" << options.height_px << "\n";
  std::cout << "single image:\n";
  single.print(in_view, out_of_view, dry, height);
  if (with_reference) {
    std::cout << "by change against the water-off reference (" << options.reference_frames
              << " frames kept before the valve opened):\n";
    by_reference.print(in_view, out_of_view, dry, height);
    std::cout << "as the controller does (the reference, else the single image):\n";
    controller.print(in_view, out_of_view, dry, height);
  }
  std::cout << "jet nowhere in view: " << unseen << " frames (not scored)\n";
  if (cpu_median && cpu_p90) {
    std::cout << "single-image detection, CPU time a frame: median " << std::setprecision(2)
              << *cpu_median << " ms, p90 " << *cpu_p90 << " ms, max " << cpu_max << " ms\n";
  }
  return 0;
}

}  // namespace firetrack::tools
