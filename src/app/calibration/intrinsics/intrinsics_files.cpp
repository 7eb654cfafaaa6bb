// The calibration's edges: the photo folder in, the board option parsed, the
// [camera] fragment out.

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "firetrack/app/calibration/intrinsics.hpp"
#include "photo_check.hpp"

namespace firetrack::app::calibration {

namespace {

// A TOML float however small: "%g" alone writes 0 as the integer "0".
std::string toml_float(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.10g", value);
  std::string text = buffer;
  if (text.find_first_of(".eEn") == std::string::npos) text += ".0";
  return text;
}

}  // namespace

std::optional<std::array<int, 2>> parse_board_size(const std::string& text) {
  const auto cross = text.find_first_of("xX");
  if (cross == std::string::npos || cross == 0 || cross + 1 >= text.size()) return std::nullopt;
  const auto all_digits = [](const std::string& part) {
    return !part.empty() && part.size() <= 4 &&
           std::all_of(part.begin(), part.end(), [](unsigned char c) { return std::isdigit(c); });
  };
  const std::string columns = text.substr(0, cross);
  const std::string rows = text.substr(cross + 1);
  if (!all_digits(columns) || !all_digits(rows)) return std::nullopt;
  const std::array<int, 2> size{std::stoi(columns), std::stoi(rows)};
  if (size[0] < 2 || size[1] < 2) return std::nullopt;
  return size;
}

std::vector<NamedImage> read_image_directory(const std::filesystem::path& directory) {
  std::error_code error;
  if (!std::filesystem::is_directory(directory, error)) {
    throw IntrinsicsError("'" + directory.string() + "' is not a directory");
  }
  std::vector<std::filesystem::path> paths;
  for (const auto& entry : std::filesystem::directory_iterator(directory)) {
    if (!entry.is_regular_file()) continue;
    std::string extension = entry.path().extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    static const std::vector<std::string> kImageExtensions = {".png", ".jpg", ".jpeg",
                                                              ".bmp", ".tif", ".tiff"};
    if (std::find(kImageExtensions.begin(), kImageExtensions.end(), extension) !=
        kImageExtensions.end()) {
      paths.push_back(entry.path());
    }
  }
  if (paths.empty()) {
    throw IntrinsicsError("no photos (png, jpg, jpeg, bmp, tif, tiff) in '" + directory.string() +
                          "'");
  }
  std::sort(paths.begin(), paths.end());
  std::vector<NamedImage> images;
  for (const auto& path : paths) {
    images.push_back({path.filename().string(), cv::imread(path.string(), cv::IMREAD_GRAYSCALE)});
  }
  return images;
}

std::string camera_config_fragment(const IntrinsicsResult& result) {
  std::ostringstream text;
  text << "[camera]\n"
       << "# From firetrack-calibrate intrinsics: " << result.images.size() << " photos, "
       << std::count_if(result.images.begin(), result.images.end(),
                        [](const ImageReport& r) { return r.verdict == ImageVerdict::used; })
       << " used, reprojection RMS " << fixed_text(result.rms_px, 3) << " px.\n"
       << "# Replaces focal_length_m and linear_resolution_ppi (give one form, not both).\n"
       << "width_px = " << result.width_px << "\n"
       << "height_px = " << result.height_px << "\n"
       << "fx_px = " << fixed_text(result.fx_px, 3) << "\n"
       << "fy_px = " << fixed_text(result.fy_px, 3) << "\n"
       << "cx_px = " << fixed_text(result.cx_px, 3) << "\n"
       << "cy_px = " << fixed_text(result.cy_px, 3) << "\n"
       << "distortion = [";
  for (std::size_t i = 0; i < result.distortion.size(); ++i) {
    text << (i == 0 ? "" : ", ") << toml_float(result.distortion[i]);
  }
  text << "]   # k1, k2, p1, p2, k3\n";
  return text.str();
}

}  // namespace firetrack::app::calibration
