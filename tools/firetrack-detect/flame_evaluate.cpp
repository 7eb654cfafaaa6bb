// firetrack-detect flames: draws IR-filter sequences, each its own world
// (robot height, lens, noise, a fire's range, size and wind, distractors
// and embers about it, or distractors only), runs the flame detector and
// tracker over each with the controller's defaults, localises what they
// confirm as the controller does (the flame-base estimate), and scores it
// against the world's truth.

#include "flame_evaluate.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <opencv2/imgcodecs.hpp>
#include <optional>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "firetrack/common/statistics.hpp"
#include "firetrack/control/ground_down.hpp"
#include "firetrack/geometry/angles.hpp"
#include "firetrack/geometry/flame_base.hpp"
#include "firetrack/geometry/localisation.hpp"
#include "firetrack/sim/scene_renderer.hpp"
#include "firetrack/sim/true_camera.hpp"
#include "firetrack/vision/flame_detector.hpp"
#include "firetrack/vision/flame_tracker.hpp"

namespace firetrack::tools {
namespace {

using nlohmann::json;
constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kFrameRateHz = 25.0;
constexpr double kLinkM = 0.6;
// The lenses drawn from (horizontal field, degrees): one renderer each.
constexpr std::array<double, 4> kFieldsDeg{45.0, 55.0, 60.0, 70.0};

// A seeded stream with the same draws on every standard library: splitmix64
// seeds mt19937_64, whose sequence is fixed; doubles from its top 53 bits.
class Draws {
 public:
  Draws(std::uint64_t seed, std::uint64_t index) : engine_(splitmix(seed ^ splitmix(index + 1))) {}
  double uniform(double low, double high) {
    return low + (high - low) * static_cast<double>(engine_() >> 11) * 0x1.0p-53;
  }
  double log_uniform(double low, double high) {
    return std::exp(uniform(std::log(low), std::log(high)));
  }
  bool chance(double share) { return uniform(0.0, 1.0) < share; }
  std::uint64_t bits() { return engine_(); }

 private:
  static std::uint64_t splitmix(std::uint64_t z) {
    z += 0x9E3779B97F4A7C15ULL;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  std::mt19937_64 engine_;
};

Eigen::Vector2d polar(double range_m, double angle_rad) {
  return range_m * Eigen::Vector2d(std::cos(angle_rad), std::sin(angle_rad));
}

// The hot things that are not a fire.
enum class HotKind { exhaust, water_glint, hot_object, embers };
const char* name_of(HotKind kind) {
  switch (kind) {
    case HotKind::exhaust:
      return "exhaust";
    case HotKind::water_glint:
      return "water_glint";
    case HotKind::hot_object:
      return "hot_object";
    case HotKind::embers:
      return "embers";
  }
  return "?";
}

struct Sequence {
  double height_m = 20.0;
  std::size_t lens = 0;
  sim::RenderSettings render;
  geometry::JointAngles joints;
  bool has_fire = false;
  sim::RenderedFire fire;  // when has_fire
  double range_m = 0.0;    // from the robot's foot to the fire (or the distractors)
  double wind_mps = 0.0;
  std::vector<sim::ScenarioDistractor> distractors;
  std::vector<sim::RenderedFire> embers;  // fires that are out and still glow
  std::vector<HotKind> kinds;
  std::uint64_t first_frame = 0;
};

geometry::CameraIntrinsics intrinsics_of(double field_deg, cv::Size size) {
  geometry::CameraIntrinsics in;
  in.fx_px = 0.5 * size.width / std::tan(geometry::radians_from_degrees(0.5 * field_deg));
  in.fy_px = in.fx_px;
  in.cx_px = 0.5 * (size.width - 1);
  in.cy_px = 0.5 * (size.height - 1);
  in.width_px = size.width;
  in.height_px = size.height;
  return in;
}

geometry::RobotGeometry robot_of(double height_m) {
  geometry::RobotGeometry robot;
  robot.height_m = height_m;
  robot.link_m = kLinkM;
  return robot;
}

void add_hot_thing(Draws& draw, const Eigen::Vector2d& at, Sequence& sequence,
                   std::uint32_t index) {
  const auto kind = static_cast<HotKind>(static_cast<int>(draw.uniform(0.0, 4.0)) % 4);
  sequence.kinds.push_back(kind);
  if (kind == HotKind::embers) {
    sim::RenderedFire embers;
    embers.ground_m = at;
    embers.intensity = 0.0;
    embers.diameter_m = 0.0;
    embers.burnt_diameter_m = draw.uniform(0.5, 3.0);
    // From just out (glowing at most as bright as flames in the band) to
    // nearly cold.
    embers.residue_glow = draw.log_uniform(0.02, 0.8);
    embers.index = index;
    sequence.embers.push_back(embers);
    return;
  }
  sim::ScenarioDistractor d;
  d.x_m = at.x();
  d.y_m = at.y();
  if (kind == HotKind::exhaust) {
    d.kind = sim::DistractorKind::exhaust;
    d.size_m = draw.uniform(0.5, 2.0);
    d.temperature_c = draw.uniform(150.0, 900.0);
    d.height_m = draw.uniform(0.3, 1.5);
    d.direction_deg = draw.uniform(-180.0, 180.0);
  } else if (kind == HotKind::water_glint) {
    d.kind = sim::DistractorKind::water_glint;
    d.size_m = draw.uniform(1.0, 6.0);
    d.glint_level = draw.uniform(0.1, 0.8);
    d.ripple_hz = draw.uniform(1.0, 10.0);
  } else {
    d.kind = sim::DistractorKind::hot_object;
    d.size_m = draw.uniform(0.3, 1.5);
  }
  sequence.distractors.push_back(d);
}

Sequence draw_sequence(const FlameEvaluateOptions& options, int index) {
  Draws draw(options.seed, static_cast<std::uint64_t>(index));
  Sequence s;
  s.height_m = draw.uniform(10.0, 30.0);
  s.lens = static_cast<std::size_t>(draw.uniform(0.0, 4.0)) % kFieldsDeg.size();
  s.render.size = cv::Size(options.width_px, options.height_px);
  s.render.noise_sigma = draw.uniform(1.0, 5.0);
  s.render.ir_background_level = draw.uniform(12.0, 30.0);
  s.render.seed = draw.bits() >> 1;
  s.render.frame_rate_hz = kFrameRateHz;
  s.first_frame = static_cast<std::uint64_t>(draw.uniform(0.0, 10000.0));

  // Where it is: uniform over the area from 8 to 65 m (config/sim.toml's
  // monitoring radius), in any direction.
  s.range_m = std::sqrt(draw.uniform(8.0 * 8.0, 65.0 * 65.0));
  const double azimuth = draw.uniform(-std::numbers::pi, std::numbers::pi);
  const Eigen::Vector2d target = polar(s.range_m, azimuth);
  s.wind_mps = draw.uniform(0.0, 8.0);
  const Eigen::Vector2d wind = polar(s.wind_mps, draw.uniform(0.0, kTwoPi));
  s.has_fire = draw.chance(0.6);
  int others = 0;
  if (s.has_fire) {
    s.fire.ground_m = target;
    s.fire.diameter_m = draw.log_uniform(0.3, 3.0);
    s.fire.flame_height_m = std::min(6.0, s.fire.diameter_m * draw.uniform(0.8, 2.5));
    s.fire.intensity = draw.uniform(0.5, 1.0);
    s.fire.wind_mps = wind;
    s.fire.index = 0;
    others = static_cast<int>(draw.uniform(0.0, 3.0));
  } else {
    others = 1 + static_cast<int>(draw.uniform(0.0, 3.0));
  }
  for (int k = 0; k < others; ++k) {
    // Beside the fire (3 to 12 m off), or about the target without one.
    const double off_m = s.has_fire ? draw.uniform(3.0, 12.0) : draw.uniform(0.0, 8.0);
    add_hot_thing(draw, target + polar(off_m, draw.uniform(0.0, kTwoPi)), s,
                  static_cast<std::uint32_t>(k + 1));
  }
  // The camera looks about the target, which lies anywhere in the middle
  // of the view.
  const double field = kFieldsDeg[s.lens];
  s.joints.theta1_deg = geometry::degrees_from_radians(azimuth) + draw.uniform(-0.25, 0.25) * field;
  s.joints.theta2_deg = geometry::degrees_from_radians(std::atan(s.range_m / s.height_m)) +
                        draw.uniform(-0.12, 0.12) * field;
  return s;
}

struct SequenceScore {
  bool fire_in_view = false;
  bool confirmed = false;
  int frames_to_confirm = -1;
  std::vector<double> errors_m;  // per frame confirmed, the estimate's distance to the centre
  int false_tracks = 0;          // confirmed tracks away from the fire
  std::vector<std::string> false_near;
  // The tracks' flicker once they have confirm_hits hits: on the fire, and
  // the largest elsewhere.
  std::vector<double> fire_flicker;
  std::vector<double> fire_peak_contrast;  // grey levels over the background
  std::vector<double> fire_mean_contrast;
  double other_flicker_max = 0.0;
};

// What a confirmed track is nearest to, for the record.
std::string nearest_thing(const Sequence& s, const Eigen::Vector2d& at) {
  double best = 1e18;
  std::string name = "nothing";
  std::size_t distractor = 0;
  std::size_t ember = 0;
  for (const HotKind kind : s.kinds) {
    Eigen::Vector2d where;
    if (kind == HotKind::embers) {
      where = s.embers[ember++].ground_m;
    } else {
      const auto& d = s.distractors[distractor++];
      where = {d.x_m, d.y_m};
    }
    const double distance = (where - at).norm();
    if (distance < best) {
      best = distance;
      name = name_of(kind);
    }
  }
  return name;
}

Expected<geometry::FlameBaseEstimate, geometry::LocaliseFailure> locate_base(
    const geometry::GroundLocaliser& localiser, const vision::FlameCandidate& flame,
    const geometry::JointAngles& joints) {
  std::array<geometry::FlameBaseRow, vision::FlameCandidate::kMaxBaseRows> rows;
  const auto count = static_cast<std::size_t>(flame.base_row_count);
  for (std::size_t k = 0; k < count; ++k) {
    const vision::FlameCandidate::Row& row = flame.base_rows[k];
    rows[k] = {{row.left_px.x, row.left_px.y}, {row.right_px.x, row.right_px.y}};
  }
  return geometry::locate_flame_base(localiser, {flame.bottom_px.x, flame.bottom_px.y},
                                     std::span(rows.data(), count),
                                     static_cast<std::size_t>(flame.base_band_rows), joints);
}

SequenceScore score_sequence(const Sequence& s, sim::SceneRenderer& renderer,
                             const FlameEvaluateOptions& options, cv::Mat& frame) {
  const geometry::CameraIntrinsics in = intrinsics_of(kFieldsDeg[s.lens], s.render.size);
  const geometry::RobotGeometry robot = robot_of(s.height_m);
  const geometry::GroundLocaliser localiser{geometry::RobotKinematics(robot),
                                            geometry::CameraModel(in)};
  const sim::TrueCamera camera(sim::robot_as_believed(robot), sim::lens_of(in));
  renderer.set_scene(s.render, s.distractors);
  std::vector<sim::RenderedFire> fires = s.embers;
  if (s.has_fire) fires.push_back(s.fire);

  SequenceScore score;
  if (s.has_fire)
    score.fire_in_view = camera.pixel_from_ground(s.fire.ground_m, s.joints).has_value();
  vision::FlameDetector detector;
  vision::FlameTracker tracker;
  vision::FlameDetection detection;
  std::vector<std::uint32_t> false_ids;
  const double match_m = s.has_fire ? std::max(2.0, s.fire.diameter_m) : 0.0;
  for (int k = 0; k < options.frames; ++k) {
    renderer.render_ir({&camera, s.joints}, fires, s.first_frame + static_cast<std::uint64_t>(k),
                       frame);
    // As the controller measures it: each base at its blob's end toward
    // the ground below the camera, from the base's rows.
    const control::GroundDown down(localiser, s.joints);
    detector.detect(frame, detection, &down);
    if (detection.verdict != vision::FrameVerdict::usable) continue;
    tracker.update(detection, frame.size());
    bool fire_now = false;
    for (const vision::TrackedFlame& flame : tracker.flames()) {
      const auto base = locate_base(localiser, flame.latest, s.joints);
      const bool on_fire =
          s.has_fire && base && (base->centre_m - s.fire.ground_m).norm() <= match_m;
      if (flame.hits_in_window >= vision::FlameTrackerParams{}.confirm_hits) {
        if (on_fire) {
          score.fire_flicker.push_back(flame.flicker);
          score.fire_peak_contrast.push_back(flame.latest.peak_intensity -
                                             detection.background_grey);
          score.fire_mean_contrast.push_back(flame.latest.mean_intensity -
                                             detection.background_grey);
        } else {
          score.other_flicker_max = std::max(score.other_flicker_max, flame.flicker);
        }
      }
      if (!flame.confirmed) continue;
      if (on_fire) {
        if (!fire_now) score.errors_m.push_back((base->centre_m - s.fire.ground_m).norm());
        fire_now = true;
        continue;
      }
      if (std::find(false_ids.begin(), false_ids.end(), flame.id) == false_ids.end()) {
        false_ids.push_back(flame.id);
        score.false_near.push_back(base ? nearest_thing(s, base->centre_m) : "unlocalised");
      }
    }
    if (fire_now && !score.confirmed) {
      score.confirmed = true;
      score.frames_to_confirm = k + 1;
    }
  }
  score.false_tracks = static_cast<int>(false_ids.size());
  return score;
}

json quantiles(std::vector<double> values) {
  if (values.empty()) return {{"count", 0}, {"median", nullptr}, {"p90", nullptr}};
  return {{"count", values.size()},
          {"median", *percentile(values, 0.5)},
          {"p90", *percentile(values, 0.9)}};
}

}  // namespace

int run_flame_evaluate(const FlameEvaluateOptions& options) {
  if (options.sequences < 1 || options.frames < 7) {
    std::cerr << "firetrack-detect flames: --sequences must be at least 1 and --frames at least 7"
                 " (the tracker's window)\n";
    return 2;
  }
  std::array<std::unique_ptr<sim::SceneRenderer>, kFieldsDeg.size()> renderers;
  cv::Mat frame;
  json per_sequence = json::array();
  struct Bin {
    double low, high;
    int fires = 0;
    int confirmed = 0;
  };
  std::array<Bin, 3> range_bins{{{8.0, 25.0}, {25.0, 45.0}, {45.0, 65.01}}};
  std::array<Bin, 3> size_bins{{{0.0, 0.6}, {0.6, 1.5}, {1.5, 3.01}}};
  int fires = 0;
  int confirmed = 0;
  int fire_false_tracks = 0;
  int distractor_only = 0;
  int distractor_only_false = 0;
  json false_by_kind = json::object();
  std::vector<double> errors_m;
  std::vector<double> error_shares;
  std::vector<double> frames_to_confirm;
  for (int index = 0; index < options.sequences; ++index) {
    const Sequence s = draw_sequence(options, index);
    auto& renderer = renderers[s.lens];
    if (!renderer) renderer = std::make_unique<sim::SceneRenderer>(s.render, s.distractors);
    const SequenceScore score = score_sequence(s, *renderer, options, frame);
    json record = {{"index", index},
                   {"fire", s.has_fire},
                   {"range_m", s.range_m},
                   {"height_m", s.height_m},
                   {"field_deg", kFieldsDeg[s.lens]},
                   {"wind_mps", s.wind_mps},
                   {"false_tracks", score.false_tracks},
                   {"false_near", score.false_near},
                   {"other_flicker_max", score.other_flicker_max}};
    if (!score.fire_flicker.empty()) {
      record["fire_flicker"] = quantiles(score.fire_flicker);
      record["fire_flicker_min"] =
          *std::min_element(score.fire_flicker.begin(), score.fire_flicker.end());
      record["fire_peak_contrast_min"] =
          *std::min_element(score.fire_peak_contrast.begin(), score.fire_peak_contrast.end());
      record["fire_mean_contrast_min"] =
          *std::min_element(score.fire_mean_contrast.begin(), score.fire_mean_contrast.end());
    }
    json kinds = json::array();
    for (const HotKind kind : s.kinds) kinds.push_back(name_of(kind));
    record["distractors"] = kinds;
    for (const std::string& near : score.false_near) {
      false_by_kind[near] = false_by_kind.value(near, 0) + 1;
    }
    if (s.has_fire) {
      ++fires;
      record["diameter_m"] = s.fire.diameter_m;
      record["flame_height_m"] = s.fire.flame_height_m;
      record["in_view"] = score.fire_in_view;
      record["confirmed"] = score.confirmed;
      fire_false_tracks += score.false_tracks;
      if (score.confirmed) {
        ++confirmed;
        const double median_error = *percentile(score.errors_m, 0.5);
        record["error_m"] = median_error;
        record["frames_to_confirm"] = score.frames_to_confirm;
        errors_m.push_back(median_error);
        error_shares.push_back(median_error / s.fire.diameter_m);
        frames_to_confirm.push_back(score.frames_to_confirm);
      }
      for (Bin& bin : range_bins) {
        if (s.range_m >= bin.low && s.range_m < bin.high) {
          ++bin.fires;
          bin.confirmed += score.confirmed ? 1 : 0;
        }
      }
      for (Bin& bin : size_bins) {
        if (s.fire.diameter_m >= bin.low && s.fire.diameter_m < bin.high) {
          ++bin.fires;
          bin.confirmed += score.confirmed ? 1 : 0;
        }
      }
    } else {
      ++distractor_only;
      distractor_only_false += score.false_tracks > 0 ? 1 : 0;
    }
    if (!options.save_folder.empty()) {
      std::filesystem::create_directories(options.save_folder);
      cv::imwrite((std::filesystem::path(options.save_folder) /
                   ("flames_" + std::to_string(index) + ".png"))
                      .string(),
                  frame);
    }
    per_sequence.push_back(record);
  }
  auto rate = [](int part, int whole) -> json {
    return whole > 0 ? json(static_cast<double>(part) / whole) : json(nullptr);
  };
  json bins_out = json::array();
  for (const Bin& bin : range_bins) {
    bins_out.push_back({{"range_m", {bin.low, std::min(bin.high, 65.0)}},
                        {"fires", bin.fires},
                        {"confirmed_rate", rate(bin.confirmed, bin.fires)}});
  }
  json sizes_out = json::array();
  for (const Bin& bin : size_bins) {
    sizes_out.push_back({{"diameter_m", {bin.low, std::min(bin.high, 3.0)}},
                         {"fires", bin.fires},
                         {"confirmed_rate", rate(bin.confirmed, bin.fires)}});
  }
  const json summary = {{"fire_sequences",
                         {{"sequences", fires},
                          {"confirmed", confirmed},
                          {"confirmed_rate", rate(confirmed, fires)},
                          {"by_range", bins_out},
                          {"by_diameter", sizes_out},
                          {"error_m", quantiles(errors_m)},
                          {"error_diameter_share", quantiles(error_shares)},
                          {"frames_to_confirm", quantiles(frames_to_confirm)},
                          {"false_tracks", fire_false_tracks}}},
                        {"distractor_only_sequences",
                         {{"sequences", distractor_only},
                          {"with_a_false_confirmation", distractor_only_false},
                          {"false_rate", rate(distractor_only_false, distractor_only)}}},
                        {"false_confirmations_near", false_by_kind}};
  if (options.json) {
    std::cout << json{{"seed", options.seed},
                      {"sequences", options.sequences},
                      {"frames", options.frames},
                      {"summary", summary},
                      {"per_sequence", per_sequence}}
                     .dump()
              << "\n";
    return 0;
  }
  std::cout << std::fixed << std::setprecision(3);
  std::cout << "seed " << options.seed << ", " << options.sequences << " sequences of "
            << options.frames << " IR frames at " << kFrameRateHz << " fps\n";
  std::cout << "fire sequences: " << fires << ", confirmed " << confirmed << " ("
            << summary["fire_sequences"]["confirmed_rate"] << ")\n";
  for (const json& bin : bins_out) {
    std::cout << "  range " << bin["range_m"][0] << "-" << bin["range_m"][1]
              << " m: " << bin["fires"] << " fires, confirmed " << bin["confirmed_rate"] << "\n";
  }
  for (const json& bin : sizes_out) {
    std::cout << "  diameter " << bin["diameter_m"][0] << "-" << bin["diameter_m"][1]
              << " m: " << bin["fires"] << " fires, confirmed " << bin["confirmed_rate"] << "\n";
  }
  std::cout << "  flame-base error, m: " << summary["fire_sequences"]["error_m"].dump() << "\n";
  std::cout << "  error / diameter: " << summary["fire_sequences"]["error_diameter_share"].dump()
            << "\n";
  std::cout << "  frames to confirm: " << summary["fire_sequences"]["frames_to_confirm"].dump()
            << "\n";
  std::cout << "  false tracks beside fires: " << fire_false_tracks << "\n";
  std::cout << "distractor-only sequences: " << distractor_only << ", with a false confirmation "
            << distractor_only_false << "\n";
  std::cout << "false confirmations near: " << false_by_kind.dump() << "\n";
  return 0;
}

}  // namespace firetrack::tools
