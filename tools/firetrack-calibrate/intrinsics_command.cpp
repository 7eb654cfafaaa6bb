// `firetrack-calibrate intrinsics`: the camera's intrinsics and distortion
// from a folder of chessboard photos. The work is in
// firetrack_calibration_intrinsics; here only options, progress and JSON.

#include <CLI/CLI.hpp>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "firetrack/app/calibration/intrinsics.hpp"
#include "subcommand_registry.hpp"

namespace {

namespace calibration = firetrack::app::calibration;

constexpr int kExitBadInput = 2;

nlohmann::json images_json(const calibration::IntrinsicsResult& result) {
  nlohmann::json used = nlohmann::json::array();
  nlohmann::json rejected = nlohmann::json::array();
  nlohmann::json outliers = nlohmann::json::array();
  for (const auto& image : result.images) {
    if (image.verdict == calibration::ImageVerdict::used) {
      used.push_back({{"name", image.name},
                      {"reprojection_rms_px", *image.reprojection_rms_px},
                      {"sharpness", *image.sharpness},
                      {"outlier", image.outlier}});
      if (image.outlier) outliers.push_back(image.name);
    } else {
      nlohmann::json entry = {{"name", image.name},
                              {"verdict", std::string(calibration::describe(image.verdict))},
                              {"reason", image.reason}};
      if (image.sharpness) entry["sharpness"] = *image.sharpness;
      rejected.push_back(std::move(entry));
    }
  }
  return {{"used", used}, {"rejected", rejected}, {"outliers", outliers}};
}

void print_progress(const calibration::ImageReport& image) {
  std::cerr << "intrinsics: " << image.name << ": ";
  if (image.verdict == calibration::ImageVerdict::used) {
    std::cerr << "board found, sharpness " << static_cast<long>(*image.sharpness) << '\n';
  } else {
    std::cerr << "rejected, " << image.reason << '\n';
  }
}

class IntrinsicsCommand : public firetrack::tools::Subcommand {
 public:
  CLI::App* add(CLI::App& app) override {
    CLI::App* command = app.add_subcommand(
        "intrinsics", "camera intrinsics and distortion from chessboard photos (OpenCV)");
    command->add_option("--images", images_directory_, "folder of chessboard photos")
        ->required()
        ->check(CLI::ExistingDirectory);
    command
        ->add_option("--board", board_text_,
                     "inner corners across x down, COLSxROWS (a 10x7-square board is 9x6)")
        ->required()
        ->check(CLI::Validator(
            [](const std::string& text) {
              return calibration::parse_board_size(text)
                         ? std::string()
                         : "expected COLSxROWS inner corners, each at least 2, got '" + text + "'";
            },
            "COLSxROWS"));
    command->add_option("--square", options_.board.square_m, "square side, metres")
        ->required()
        ->check(CLI::PositiveNumber);
    command
        ->add_option("--min-sharpness", options_.min_sharpness,
                     "blur limit: variance of the Laplacian over the board")
        ->capture_default_str()
        ->check(CLI::NonNegativeNumber);
    command->add_option("--min-images", options_.min_images, "fewest usable photos")
        ->capture_default_str()
        ->check(CLI::Range(3, 1000));
    command->add_flag("--fit-k3", options_.fit_k3,
                      "fit k3 too (wide lenses, photos reaching the corners)");
    command->add_option("--write-fragment", fragment_path_,
                        "write the [camera] lines for firetrack.toml to this file");
    return command;
  }

  int run() override {
    const auto board = calibration::parse_board_size(board_text_);
    options_.board.inner_columns = (*board)[0];
    options_.board.inner_rows = (*board)[1];
    try {
      const auto images = calibration::read_image_directory(images_directory_);
      std::cerr << "intrinsics: " << images.size() << " photos in " << images_directory_ << '\n';
      // After the last photo is judged, OpenCV's fit runs for a while with
      // nothing to report: say so, rather than fall silent.
      std::size_t judged = 0;
      std::size_t boards = 0;
      const auto progress = [&](const calibration::ImageReport& image) {
        print_progress(image);
        if (image.verdict == calibration::ImageVerdict::used) ++boards;
        if (++judged == images.size() && boards >= static_cast<std::size_t>(options_.min_images)) {
          std::cerr << "intrinsics: fitting the camera to " << boards << " boards...\n";
        }
      };
      const auto result = calibration::calibrate_intrinsics(images, options_, progress);
      const std::string fragment = calibration::camera_config_fragment(result);
      if (!fragment_path_.empty()) {
        std::ofstream file(fragment_path_);
        file << fragment;
        if (!file.flush()) {
          std::cerr << "firetrack-calibrate intrinsics: cannot write the fragment to '"
                    << fragment_path_ << "'\n";
          return kExitBadInput;
        }
      }
      const nlohmann::json output = {
          {"width_px", result.width_px},
          {"height_px", result.height_px},
          {"fx_px", result.fx_px},
          {"fy_px", result.fy_px},
          {"cx_px", result.cx_px},
          {"cy_px", result.cy_px},
          {"distortion", result.distortion},
          {"rms_px", result.rms_px},
          {"images", images_json(result)},
          {"config_fragment", fragment},
          {"fragment_file",
           fragment_path_.empty() ? nlohmann::json() : nlohmann::json(fragment_path_)},
      };
      std::cout << output.dump(2) << '\n';
      return 0;
    } catch (const calibration::IntrinsicsError& error) {
      std::cerr << "firetrack-calibrate intrinsics: " << error.what() << '\n';
      return kExitBadInput;
    }
  }

 private:
  std::string images_directory_;
  std::string board_text_;
  std::string fragment_path_;
  calibration::IntrinsicsOptions options_;
};

static firetrack::tools::RegisterSubcommand<IntrinsicsCommand> registered;

}  // namespace
