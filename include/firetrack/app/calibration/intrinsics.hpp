#pragma once
// Camera intrinsics and lens distortion from photos of a flat chessboard
// (commissioning step `firetrack-calibrate intrinsics`). Each photo is
// checked (readable, same size as the others, board found, sharp) and
// rejected with the reason where it fails; the usable ones go to
// cv::calibrateCamera with the 5-coefficient model (k1, k2, p1, p2, k3), the
// order the configuration's [camera] distortion uses.

#include <array>
#include <filesystem>
#include <functional>
#include <opencv2/core.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace firetrack::app::calibration {

// The board as printed: inner corners (where four squares meet), not squares.
struct ChessboardSpec {
  int inner_columns = 0;
  int inner_rows = 0;
  double square_m = 0.0;
};

struct IntrinsicsOptions {
  ChessboardSpec board;
  // Variance of the Laplacian over the board's region, grey levels squared:
  // below it the photo is too blurred for sub-pixel corners.
  double min_sharpness = 100.0;
  // Fewer usable photos than this leave the distortion under-determined.
  int min_images = 5;
  // A photo whose reprojection RMS exceeds this many times the median (and
  // outlier_floor_px) is flagged: a moved board, a mis-ordered detection.
  double outlier_factor = 3.0;
  double outlier_floor_px = 0.3;
  // k3 only for wide lenses photographed into the corners: elsewhere it
  // trades against k1 and k2 and runs off (k3 = 0 is then reported).
  bool fit_k3 = false;
};

enum class ImageVerdict { used, unreadable, wrong_size, board_not_found, blurred };

// One photo's fate; reprojection_rms_px only where it was used.
struct ImageReport {
  std::string name;
  ImageVerdict verdict = ImageVerdict::used;
  std::string reason;  // empty where used
  std::optional<double> sharpness;
  std::optional<double> reprojection_rms_px;
  bool outlier = false;
};

struct IntrinsicsResult {
  int width_px = 0;
  int height_px = 0;
  double fx_px = 0.0;
  double fy_px = 0.0;
  double cx_px = 0.0;
  double cy_px = 0.0;
  std::array<double, 5> distortion{};  // k1, k2, p1, p2, k3
  double rms_px = 0.0;                 // over every corner of every used photo
  std::vector<ImageReport> images;     // in input order, used and rejected
};

// A photo as given: its name for the reports; an empty image is unreadable.
struct NamedImage {
  std::string name;
  cv::Mat image;
};

// The calibration cannot be done (too few usable photos, bad board spec);
// the message says why and names the rejected photos' reasons.
class IntrinsicsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Called once per photo as it is judged (name, verdict, reason).
using IntrinsicsProgress = std::function<void(const ImageReport&)>;

// Parses "COLSxROWS" (inner corners, each at least 2); nullopt if malformed.
std::optional<std::array<int, 2>> parse_board_size(const std::string& text);

// The variance of the Laplacian of `grey` inside `region` (whole image if
// empty): the blur measure the reasons quote.
double laplacian_variance(const cv::Mat& grey, const cv::Rect& region = {});

IntrinsicsResult calibrate_intrinsics(const std::vector<NamedImage>& images,
                                      const IntrinsicsOptions& options,
                                      const IntrinsicsProgress& progress = {});

// The photos in `directory` (png, jpg, jpeg, bmp, tif, tiff; by name), read
// as grey; a file OpenCV cannot decode is kept with an empty image.
std::vector<NamedImage> read_image_directory(const std::filesystem::path& directory);

// The [camera] lines for firetrack.toml.
std::string camera_config_fragment(const IntrinsicsResult& result);

std::string_view describe(ImageVerdict verdict);

}  // namespace firetrack::app::calibration
