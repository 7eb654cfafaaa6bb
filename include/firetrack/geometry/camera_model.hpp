#pragma once
// Pinhole camera with OpenCV's distortion model (k1, k2, p1, p2, k3).
// Pixels follow OpenCV: u to the right, v down, integer values at pixel
// centres. The paper's form (eq 2) describes the same camera by a focal
// length in metres and a linear resolution in pixels per inch.

#include <Eigen/Core>
#include <optional>

namespace firetrack::geometry {

// One pixel is 0.0254 / P metres on the sensor (eq 2).
constexpr double pixel_size_m_from_ppi(double linear_resolution_ppi) {
  return 0.0254 / linear_resolution_ppi;
}

struct Distortion {
  double k1 = 0.0;
  double k2 = 0.0;
  double p1 = 0.0;
  double p2 = 0.0;
  double k3 = 0.0;
  bool is_zero() const { return k1 == 0.0 && k2 == 0.0 && p1 == 0.0 && p2 == 0.0 && k3 == 0.0; }
};

struct CameraIntrinsics {
  double fx_px = 0.0;
  double fy_px = 0.0;
  double cx_px = 0.0;
  double cy_px = 0.0;
  Distortion distortion;
  int width_px = 0;
  int height_px = 0;
};

// The paper's description: square pixels, principal point at the image
// centre, no distortion.
struct PaperCameraForm {
  double focal_length_m = 0.0;
  double linear_resolution_ppi = 0.0;
  int width_px = 0;
  int height_px = 0;
};

class CameraModel {
 public:
  // The intrinsics must be valid (positive focal lengths and image size);
  // the config loader checks that before building a model.
  explicit CameraModel(const CameraIntrinsics& intrinsics);
  static CameraModel from_paper_form(const PaperCameraForm& paper);

  // The paper's form of this camera at the given sensor resolution, or
  // nullopt where that form cannot represent it (unequal focal lengths,
  // off-centre principal point, distortion).
  std::optional<PaperCameraForm> paper_form(double linear_resolution_ppi) const;

  // Normalised image coordinates (X/Z, Y/Z, eq 1 with f = 1) to a pixel,
  // distortion applied.
  Eigen::Vector2d pixel_from_normalised(const Eigen::Vector2d& normalised) const;

  // Pixel to undistorted normalised coordinates; nullopt where the
  // distortion model cannot be inverted there (outside its monotonic range).
  std::optional<Eigen::Vector2d> normalised_from_pixel(const Eigen::Vector2d& pixel_px) const;

  // True where the pixel lies on the sensor (pixel centres 0..width-1,
  // each pixel half a pixel wide either side).
  bool contains(const Eigen::Vector2d& pixel_px) const;

  const CameraIntrinsics& intrinsics() const { return intrinsics_; }
  double horizontal_fov_deg() const;
  double vertical_fov_deg() const;

 private:
  Eigen::Vector2d distort(const Eigen::Vector2d& undistorted) const;

  CameraIntrinsics intrinsics_;
};

}  // namespace firetrack::geometry
