// firetrack-detect: the detectors run offline on pictures or a video, one
// JSON object per image on stdout.
//
//   firetrack-detect flame IMAGE...            flame candidates per image
//   firetrack-detect flame --video FILE        with the temporal confirmation
//   firetrack-detect jet --nozzle U,V IMAGE... the jet and its landing point
//   firetrack-detect jet --video FILE --nozzle U,V [--reference-frames N]
//                    [--truth CSV]             against a water-off reference,
//                                              scored against the truth
//   firetrack-detect evaluate [--frames N] [--seed S] [--reference-frames N] [--json]
//   firetrack-detect flames [--sequences N] [--frames F] [--seed S] [--json]
//                                              the landing detector on frames
//                                              drawn from the simulated world
//
// --annotate DIR writes each image with its detections drawn. A missing,
// unreadable or corrupt file gives an error object for that file, the
// others are still processed, and the exit status is 2 at the end.

#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "annotation.hpp"
#include "common/cli_values.hpp"
#include "evaluate.hpp"
#include "firetrack/vision/flame_detector.hpp"
#include "firetrack/vision/flame_tracker.hpp"
#include "firetrack/vision/landing_detector.hpp"
#include "firetrack/vision/landing_video.hpp"
#include "flame_evaluate.hpp"
#include "landing_status_name.hpp"
#include "truth_csv.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace firetrack;

constexpr int kExitBadInput = 2;

json pair(const cv::Point2d& point) { return json::array({point.x, point.y}); }

bool inside_frame(const cv::Point2d& point, cv::Size size) {
  return point.x >= 0.0 && point.y >= 0.0 && point.x <= size.width - 1.0 &&
         point.y <= size.height - 1.0;
}

std::string nozzle_outside(const cv::Point2d& nozzle_px, cv::Size size) {
  std::ostringstream text;
  text << "the nozzle (" << nozzle_px.x << ", " << nozzle_px.y << ") lies outside the frame ("
       << size.width << "x" << size.height << " px)";
  return text.str();
}

// Where the landing is: in view, out of view (the jet leaves the frame's
// edge) or not known (no jet, or its water lost).
std::string landing_place(bool in_view, bool out_of_view) {
  if (in_view) return "in_view";
  return out_of_view ? "out_of_view" : "unknown";
}

json flame_json(const vision::FlameCandidate& candidate, bool confirmed) {
  return {{"bottom_px", pair(candidate.bottom_px)},
          {"centroid_px", pair(candidate.centroid_px)},
          {"bbox_px", json::array({candidate.bbox_px.x, candidate.bbox_px.y,
                                   candidate.bbox_px.width, candidate.bbox_px.height})},
          {"area_px", candidate.area_px},
          {"peak_intensity", candidate.peak_intensity},
          {"mean_intensity", candidate.mean_intensity},
          {"confidence", candidate.confidence},
          {"confirmed", confirmed}};
}

// Reads an image, or explains why not.
cv::Mat read_image(const std::string& path, std::string& error) {
  std::error_code ignored;
  if (!fs::exists(path, ignored)) {
    error = "the file does not exist";
    return {};
  }
  if (fs::is_directory(path, ignored)) {
    error = "is a directory, not an image";
    return {};
  }
  cv::Mat image = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (image.empty()) {
    error = "cannot be decoded as PNG or JPEG (unreadable or corrupt)";
    return {};
  }
  // Detectors take 8-bit grey or BGR; convert what a camera tool may save.
  if (image.depth() == CV_16U) image.convertTo(image, CV_8U, 1.0 / 257.0);
  if (image.channels() == 4) cv::cvtColor(image, image, cv::COLOR_BGRA2BGR);
  if (image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3)) {
    error = "is not an 8-bit grey or colour image";
    return {};
  }
  return image;
}

class Annotator {
 public:
  explicit Annotator(std::string folder) : folder_(std::move(folder)) {
    if (!folder_.empty()) fs::create_directories(folder_);
  }
  bool enabled() const { return !folder_.empty(); }
  // Writes next to nothing else: DIR/<stem>[suffix].png.
  void write(const std::string& source, const std::string& suffix, const cv::Mat& image) const {
    const fs::path target =
        fs::path(folder_) / (fs::path(source).stem().string() + suffix + ".png");
    if (!cv::imwrite(target.string(), image)) {
      std::cerr << "firetrack-detect: cannot write " << target << '\n';
    }
  }

 private:
  std::string folder_;
};

// Calls `process` for every image that can be read; prints an error object
// for each one that cannot. Returns the exit status: 2 if any failed.
template <typename Process>
int for_each_image(const std::vector<std::string>& images, Process&& process) {
  int status = 0;
  for (const std::string& path : images) {
    std::string error;
    const cv::Mat frame = read_image(path, error);
    if (frame.empty()) {
      std::cout << json{{"image", path}, {"error", error}}.dump() << '\n';
      status = kExitBadInput;
      continue;
    }
    process(path, frame);
  }
  return status;
}

int run_flame_images(const std::vector<std::string>& images, const Annotator& annotator) {
  vision::FlameDetector detector;
  vision::FlameDetection detection;
  return for_each_image(images, [&](const std::string& path, const cv::Mat& frame) {
    detector.detect(frame, detection);
    json flames = json::array();
    for (const auto& candidate : detection.candidates)
      flames.push_back(flame_json(candidate, false));
    std::cout << json{{"image", path},
                      {"frame", std::string(vision::describe(detection.verdict))},
                      {"flames", flames}}
                     .dump()
              << '\n';
    if (annotator.enabled())
      annotator.write(path, "", tools::annotate_flames(frame, detection, nullptr));
  });
}

int run_flame_video(const std::string& path, const Annotator& annotator) {
  std::error_code ignored;
  if (!fs::is_regular_file(path, ignored)) {
    std::cout << json{{"image", path}, {"error", "the video file does not exist"}}.dump() << '\n';
    return kExitBadInput;
  }
  // FFmpeg only: the other back-ends would take a file name for a camera
  // pipeline or an image sequence and say something confusing.
  cv::VideoCapture video(path, cv::CAP_FFMPEG);
  if (!video.isOpened()) {
    std::cout << json{{"image", path}, {"error", "cannot be opened as a video"}}.dump() << '\n';
    return kExitBadInput;
  }
  vision::FlameDetector detector;
  vision::FlameTracker tracker;
  vision::FlameDetection detection;
  cv::Mat frame;
  int index = 0;
  for (; video.read(frame); ++index) {
    detector.detect(frame, detection);
    if (detection.verdict == vision::FrameVerdict::usable) tracker.update(detection, frame.size());
    json flames = json::array();
    for (const auto& flame : tracker.flames()) {
      if (flame.frames_since_seen != 0) continue;
      json entry = flame_json(flame.latest, flame.confirmed);
      entry["id"] = flame.id;
      entry["flicker"] = flame.flicker;
      flames.push_back(entry);
    }
    std::cout << json{{"image", path},
                      {"frame_index", index},
                      {"frame", std::string(vision::describe(detection.verdict))},
                      {"flames", flames}}
                     .dump()
              << '\n';
    if (annotator.enabled()) {
      annotator.write(path, "_" + std::to_string(index),
                      tools::annotate_flames(frame, detection, &tracker.flames()));
    }
  }
  if (index == 0) {
    std::cout << json{{"image", path}, {"error", "the video has no readable frame"}}.dump() << '\n';
    return kExitBadInput;
  }
  return 0;
}

int run_jet(const std::vector<std::string>& images, const cv::Point2d& nozzle_px,
            const Annotator& annotator) {
  vision::LandingPointDetector detector;
  vision::JetDetection detection;
  int status = 0;
  const int read_status = for_each_image(images, [&](const std::string& path,
                                                     const cv::Mat& frame) {
    if (!inside_frame(nozzle_px, frame.size())) {
      std::cout << json{{"image", path}, {"error", nozzle_outside(nozzle_px, frame.size())}}.dump()
                << '\n';
      status = kExitBadInput;
      return;
    }
    detector.detect(frame, nozzle_px, detection);
    json points = json::array();
    for (const auto& point : detection.points) points.push_back(pair(point));
    json jet = {{"found", detection.found},
                {"confidence", detection.confidence},
                {"points", points},
                {"status", tools::status_name(detection.status)},
                {"jet_found", detection.jet_found},
                {"landing", landing_place(detection.found, detection.landing_out_of_view)}};
    if (detection.landing_out_of_view) jet["exit_px"] = pair(detection.exit_px);
    // Where the water ends when no landing was found (display only: no
    // splash check passed).
    if (!detection.found && detection.jet_found && !detection.landing_out_of_view)
      jet["water_end_px"] = pair(detection.landing_px);
    if (detection.found) {
      jet["landing_px"] = pair(detection.landing_px);
      jet["line"] = json::array({detection.a0, detection.a1});
      jet["line_scan_axis"] = detection.scanned_by_rows ? "rows" : "columns";
      jet["splash_centre_px"] = pair(detection.splash_centre_px);
      jet["splash_radius_px"] = detection.splash_radius_px;
    }
    std::cout << json{{"image", path},
                      {"frame", std::string(vision::describe(detection.verdict))},
                      {"jet", jet}}
                     .dump()
              << '\n';
    if (annotator.enabled())
      annotator.write(path, "", tools::annotate_jet(frame, nozzle_px, detection));
  });
  return std::max(status, read_status);
}

json score_json(const tools::LandingScore& score) {
  const auto number_or_null = [](const std::optional<double>& value) {
    return value ? json(*value) : json(nullptr);
  };
  json in_view = {{"frames", score.in_view_frames},
                  {"found", score.found},
                  {"found_rate", score.in_view_frames > 0
                                     ? json(static_cast<double>(score.found) / score.in_view_frames)
                                     : json(nullptr)},
                  {"median_error_px", number_or_null(tools::error_quantile(score.errors_px, 0.5))},
                  {"p90_error_px", number_or_null(tools::error_quantile(score.errors_px, 0.9))}};
  json out_of_view = {{"frames", score.out_of_view_frames},
                      {"reported_out_of_view", score.reported_out_of_view},
                      {"landings_reported", score.landings_reported_out_of_view}};
  return {{"in_view", in_view},
          {"out_of_view", out_of_view},
          {"reference_frames_skipped", score.reference_frames}};
}

// The jet over a video: the first frames are the water-off reference, the
// rest are judged against it; with truth, the score at the end.
int run_jet_video(const std::string& path, const cv::Point2d& nozzle_px, int reference_frames,
                  const std::string& truth_path) {
  std::map<int, tools::TruthLanding> truth;
  if (!truth_path.empty()) {
    try {
      truth = tools::read_truth_csv(truth_path);
    } catch (const tools::TruthCsvError& error) {
      std::cout << json{{"truth", truth_path}, {"error", error.what()}}.dump() << '\n';
      return kExitBadInput;
    }
  }
  std::error_code ignored;
  if (!fs::is_regular_file(path, ignored)) {
    std::cout << json{{"video", path}, {"error", "the video file does not exist"}}.dump() << '\n';
    return kExitBadInput;
  }
  cv::VideoCapture video(path, cv::CAP_FFMPEG);
  if (!video.isOpened()) {
    std::cout << json{{"video", path}, {"error", "cannot be opened as a video"}}.dump() << '\n';
    return kExitBadInput;
  }
  vision::VideoLandingParams params;
  params.reference_frames = reference_frames;
  vision::VideoLandingDetector detector(params, nozzle_px);
  vision::VideoLanding landing;
  tools::LandingScore frame_score;
  tools::LandingScore window_score;
  cv::Mat frame;
  int index = 0;
  for (; video.read(frame); ++index) {
    if (index == 0 && !inside_frame(nozzle_px, frame.size())) {
      std::cout << json{{"video", path}, {"error", nozzle_outside(nozzle_px, frame.size())}}.dump()
                << '\n';
      return kExitBadInput;
    }
    detector.process(frame, landing);
    json line = {{"video", path}, {"frame_index", index}};
    if (landing.reference) {
      line["reference"] = true;
    } else {
      json points = json::array();
      for (std::size_t k = 0; k < landing.points.size(); k += 4)
        points.push_back(pair(landing.points[k]));
      json jet = {{"jet_found", landing.jet_found},
                  {"landing", landing_place(landing.landing_in_view, landing.landing_out_of_view)},
                  {"points", points}};
      if (landing.landing_in_view) {
        jet["landing_px"] = pair(landing.landing_px);
        jet["splash_radius_px"] = landing.splash_radius_px;
      }
      if (landing.landing_out_of_view) jet["exit_px"] = pair(landing.exit_px);
      json window = {{"landings", landing.window_landings}};
      if (landing.window_found) {
        window["landing_px"] = pair(landing.window_landing_px);
        window["spread_px"] = landing.window_spread_px;
      }
      jet["window"] = window;
      line["jet"] = jet;
    }
    std::cout << line.dump() << '\n';
    const auto truth_here = truth.find(index);
    if (truth_here == truth.end()) continue;
    tools::ReportedLanding reported;
    reported.judged = !landing.reference;
    reported.in_view = landing.landing_in_view;
    reported.out_of_view = landing.landing_out_of_view;
    reported.landing_px = landing.landing_px;
    tools::add_to_score(truth_here->second, reported, frame_score);
    reported.in_view = landing.landing_in_view && landing.window_found;
    reported.landing_px = landing.window_landing_px;
    tools::add_to_score(truth_here->second, reported, window_score);
  }
  if (index == 0) {
    std::cout << json{{"video", path}, {"error", "the video has no readable frame"}}.dump() << '\n';
    return kExitBadInput;
  }
  if (!truth.empty()) {
    std::cout << json{{"video", path},
                      {"truth", truth_path},
                      {"frames_read", index},
                      {"score",
                       {{"frame", score_json(frame_score)}, {"window", score_json(window_score)}}}}
                     .dump()
              << '\n';
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "firetrack-detect: flame and water-jet detection on pictures or a video, one JSON object per "
      "image"};
  app.require_subcommand(1);
  std::vector<std::string> images;
  std::string video_path;
  std::string nozzle_text;
  std::string annotate_folder;

  CLI::App* flame = app.add_subcommand("flame", "flame candidates in IR-filter frames");
  flame->add_option("images", images, "PNG or JPEG files");
  flame->add_option("--video", video_path,
                    "a video: runs the temporal confirmation over its frames");
  flame->add_option("--annotate", annotate_folder, "write annotated images into this folder");

  CLI::App* jet = app.add_subcommand("jet", "the water jet's landing point in visible frames");
  int reference_frames = 10;
  std::string truth_path;
  jet->add_option("images", images, "PNG or JPEG files");
  jet->add_option("--video", video_path,
                  "a video whose first frames show the view with the water off");
  jet->add_option("--reference-frames", reference_frames,
                  "with --video: this many frames from the start make the water-off reference")
      ->check(CLI::Range(1, 1000));
  jet->add_option("--truth", truth_path,
                  "with --video: a CSV of frame,u,v (or frame,out,out) to score the landings");
  jet->add_option("--nozzle", nozzle_text, "where the jet enters the image, U,V in pixels")
      ->required();
  jet->add_option("--annotate", annotate_folder, "write annotated images into this folder");

  CLI::App* evaluate = app.add_subcommand(
      "evaluate", "the landing detector on frames drawn from the simulated world, scored");
  tools::EvaluateOptions evaluation;
  evaluate->add_option("--frames", evaluation.frames, "how many frames to draw")
      ->check(CLI::Range(1, 100000));
  evaluate->add_option("--seed", evaluation.seed, "the draws' seed (printed)");
  evaluate->add_option("--width", evaluation.width_px, "frame width, px")
      ->check(CLI::Range(64, 4096));
  evaluate->add_option("--height", evaluation.height_px, "frame height, px")
      ->check(CLI::Range(64, 4096));
  evaluate
      ->add_option("--reference-frames", evaluation.reference_frames,
                   "water-off frames kept before each frame, which is then also judged by change "
                   "against them as the controller does (0: the single image only)")
      ->check(CLI::Range(0, 50));
  evaluate->add_flag("--json", evaluation.json,
                     "one JSON object with every frame's draw and result");
  evaluate->add_option("--save", evaluation.save_folder,
                       "write each frame (PNG) and its draw and truth (JSON) into this folder");

  CLI::App* flames = app.add_subcommand(
      "flames", "the flame detector and tracker on IR sequences drawn from the simulated world");
  tools::FlameEvaluateOptions flame_evaluation;
  flames->add_option("--sequences", flame_evaluation.sequences, "how many sequences to draw")
      ->check(CLI::Range(1, 100000));
  flames->add_option("--frames", flame_evaluation.frames, "frames per sequence (25 per second)")
      ->check(CLI::Range(7, 10000));
  flames->add_option("--seed", flame_evaluation.seed, "the draws' seed (printed)");
  flames->add_option("--width", flame_evaluation.width_px, "frame width, px")
      ->check(CLI::Range(64, 4096));
  flames->add_option("--height", flame_evaluation.height_px, "frame height, px")
      ->check(CLI::Range(64, 4096));
  flames->add_flag("--json", flame_evaluation.json, "one JSON object with every sequence's score");
  flames->add_option("--save", flame_evaluation.save_folder,
                     "write each sequence's last frame (PNG) into this folder");

  cv::Point2d nozzle_px;
  try {
    app.parse(argc, argv);
    if (flame->parsed() && images.empty() == video_path.empty()) {
      throw CLI::ValidationError("flame", "give either image files or --video FILE");
    }
    if (jet->parsed()) {
      if (images.empty() == video_path.empty())
        throw CLI::ValidationError("jet", "give either image files or --video FILE");
      if (video_path.empty() && (!truth_path.empty() || jet->count("--reference-frames") > 0))
        throw CLI::ValidationError("jet", "--truth and --reference-frames need --video FILE");
      if (!video_path.empty() && !annotate_folder.empty())
        throw CLI::ValidationError("jet", "--annotate is for image files, not --video");
      const auto nozzle = tools::parse_pair(nozzle_text);
      if (!nozzle)
        throw CLI::ValidationError("--nozzle", "expected U,V in pixels, got '" + nozzle_text + "'");
      nozzle_px = {(*nozzle)[0], (*nozzle)[1]};
    }
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help();
    return 0;
  } catch (const CLI::ParseError& error) {
    const CLI::App* failed = app.get_subcommands().empty() ? &app : app.get_subcommands().front();
    std::cerr << "firetrack-detect: " << error.what() << "\n\n" << failed->help();
    return kExitBadInput;
  }

  try {
    if (evaluate->parsed()) return tools::run_evaluate(evaluation);
    if (flames->parsed()) return tools::run_flame_evaluate(flame_evaluation);
    const Annotator annotator(annotate_folder);
    if (jet->parsed() && !video_path.empty())
      return run_jet_video(video_path, nozzle_px, reference_frames, truth_path);
    if (jet->parsed()) return run_jet(images, nozzle_px, annotator);
    if (!video_path.empty()) return run_flame_video(video_path, annotator);
    return run_flame_images(images, annotator);
  } catch (const std::exception& error) {
    std::cerr << "firetrack-detect: " << error.what() << '\n';
    return kExitBadInput;
  }
}
