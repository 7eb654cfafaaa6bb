// firetrack-detect: the detectors run offline on pictures or a video, one
// JSON object per image on stdout.
//
//   firetrack-detect flame IMAGE...            flame candidates per image
//   firetrack-detect flame --video FILE        with the temporal confirmation
//   firetrack-detect jet --nozzle U,V IMAGE... the jet and its landing point
//
// --annotate DIR writes each image with its detections drawn. A missing,
// unreadable or corrupt file gives an error object for that file, the
// others are still processed, and the exit status is 2 at the end.

#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <string>
#include <vector>

#include "annotation.hpp"
#include "common/cli_values.hpp"
#include "firetrack/vision/flame_detector.hpp"
#include "firetrack/vision/flame_tracker.hpp"
#include "firetrack/vision/landing_detector.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace firetrack;

constexpr int kExitBadInput = 2;

json pair(const cv::Point2d& point) { return json::array({point.x, point.y}); }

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
  return for_each_image(images, [&](const std::string& path, const cv::Mat& frame) {
    detector.detect(frame, nozzle_px, detection);
    json points = json::array();
    for (const auto& point : detection.points) points.push_back(pair(point));
    json jet = {
        {"found", detection.found}, {"confidence", detection.confidence}, {"points", points}};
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
  jet->add_option("images", images, "PNG or JPEG files")->required();
  jet->add_option("--nozzle", nozzle_text, "where the jet enters the image, U,V in pixels")
      ->required();
  jet->add_option("--annotate", annotate_folder, "write annotated images into this folder");

  cv::Point2d nozzle_px;
  try {
    app.parse(argc, argv);
    if (flame->parsed() && images.empty() == video_path.empty()) {
      throw CLI::ValidationError("flame", "give either image files or --video FILE");
    }
    if (jet->parsed()) {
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
    const Annotator annotator(annotate_folder);
    if (jet->parsed()) return run_jet(images, nozzle_px, annotator);
    if (!video_path.empty()) return run_flame_video(video_path, annotator);
    return run_flame_images(images, annotator);
  } catch (const std::exception& error) {
    std::cerr << "firetrack-detect: " << error.what() << '\n';
    return kExitBadInput;
  }
}
