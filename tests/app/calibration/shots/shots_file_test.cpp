// The shots file and the fit's outputs: [[shot]] tables read with every
// problem named by line and key, the config fragment read back by the
// configuration loader, the plot written at the size asked.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "shots_fixture.hpp"

namespace firetrack::app::calibration {
namespace {

using ::testing::HasSubstr;
using namespace firetrack::app::calibration::shots_testing;

TEST(ShotsFile, ReadsLandingPointsAndRanges) {
  const auto shots = parse_shots(
      "[[shot]]\ntheta1_deg = 45.0\ntheta2_deg = 60\nx_m = 30.0\ny_m = 40.0\n\n"
      "[[shot]]\ntheta1_deg = 10\ntheta2_deg = 30.5\nrange_m = 12.5\n",
      "shots.toml");
  ASSERT_TRUE(shots.has_value()) << shots.error();
  ASSERT_EQ(shots->size(), 2u);
  EXPECT_EQ((*shots)[0].line, 1);
  EXPECT_DOUBLE_EQ((*shots)[0].range_m, 50.0);
  ASSERT_TRUE((*shots)[0].landing_m.has_value());
  EXPECT_EQ((*shots)[1].line, 7);
  EXPECT_FALSE((*shots)[1].landing_m.has_value());
  EXPECT_DOUBLE_EQ((*shots)[1].range_m, 12.5);
  EXPECT_DOUBLE_EQ((*shots)[1].theta2_deg, 30.5);
}

TEST(ShotsFile, NamesEveryProblemByLineAndKey) {
  const auto shots = parse_shots(
      "[[shot]]\ntheta1_deg = 45.0\ntheta2_deg = 60\nx_m = 30.0\n\n"
      "[[shot]]\ntheta1_deg = 10\ntheta2_deg = nan\nrange_m = 12.5\n\n"
      "[[shot]]\ntheta1_deg = 10\ntheta2_deg = 20\n\n"
      "[[shot]]\ntheta1_deg = 10\ntheta2_deg = 20\nrange_m = 3\nspeed = 4\n",
      "shots.toml");
  ASSERT_FALSE(shots.has_value());
  EXPECT_THAT(shots.error(), HasSubstr("shots.toml:1"));
  EXPECT_THAT(shots.error(), HasSubstr("y_m"));
  EXPECT_THAT(shots.error(), HasSubstr("theta2_deg"));
  EXPECT_THAT(shots.error(), HasSubstr("needs the landing point"));
  EXPECT_THAT(shots.error(), HasSubstr("speed"));
}

TEST(ShotsFile, RefusesAFileWithoutShots) {
  const auto shots = parse_shots("# nothing yet\n", "empty.toml");
  ASSERT_FALSE(shots.has_value());
  EXPECT_THAT(shots.error(), HasSubstr("empty.toml: has no [[shot]] table"));
}

TEST(ShotsFile, RefusesBothLandingPointAndRange) {
  const auto shots = parse_shots(
      "[[shot]]\ntheta1_deg = 45.0\ntheta2_deg = 60\nx_m = 30.0\ny_m = 1\nrange_m = 30\n",
      "s.toml");
  ASSERT_FALSE(shots.has_value());
  EXPECT_THAT(shots.error(), HasSubstr("not both"));
}

TEST(ShotsFragment, IsReadBackByTheConfigLoader) {
  FiretrackConfig config = load_config(kSimConfig);
  const KnownCompensation truth;
  const auto fit =
      fit_shots(simulated_shots(config, truth, 5.0, 70.0, 1.0), config, {truth.breakpoints_deg});
  ASSERT_TRUE(fit.has_value()) << fit.error();
  EXPECT_THAT(fit->config_fragment, HasSubstr("[compensation]\nbreakpoints_deg = [0.0, 35.0, "));

  // sim.toml with its [compensation] section replaced by the fragment.
  std::ifstream file(kSimConfig);
  std::stringstream text;
  text << file.rdbuf();
  std::string toml = text.str();
  const std::size_t start = toml.find("[compensation]");
  const std::size_t end = toml.find("\n[", start + 1);
  ASSERT_NE(start, std::string::npos);
  ASSERT_NE(end, std::string::npos);
  toml.replace(start, end + 1 - start, fit->config_fragment + "\n");
  const FiretrackConfig read_back = parse_config(toml, "fragment.toml");
  EXPECT_EQ(read_back.compensation_breakpoints_deg, truth.breakpoints_deg);
  ASSERT_EQ(read_back.compensation_slopes.size(), truth.slopes.size());
  for (std::size_t i = 0; i < truth.slopes.size(); ++i) {
    EXPECT_NEAR(read_back.compensation_slopes[i], truth.slopes[i], 1e-6);
  }
}

TEST(ShotsPlot, WritesAPngOfTheSizeAsked) {
  const FiretrackConfig config = load_config(kSimConfig);
  const KnownCompensation truth;
  const auto fit = fit_shots(simulated_shots(config, truth, 5.0, 70.0, 1.0, 0.2), config,
                             {truth.breakpoints_deg});
  ASSERT_TRUE(fit.has_value()) << fit.error();
  const auto path = std::filesystem::temp_directory_path() / "firetrack_shots_plot_test.png";
  std::filesystem::remove(path);
  const auto written = write_fit_plot(*fit, path, 640, 480);
  ASSERT_TRUE(written.has_value()) << written.error();
  const cv::Mat image = cv::imread(path.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(image.empty());
  EXPECT_EQ(image.cols, 640);
  EXPECT_EQ(image.rows, 480);
  // Mostly white canvas, with red dots and the blue curve drawn on it.
  int red = 0;
  int blue = 0;
  for (int row = 0; row < image.rows; ++row) {
    for (int col = 0; col < image.cols; ++col) {
      const cv::Vec3b pixel = image.at<cv::Vec3b>(row, col);
      if (pixel[2] > 180 && pixel[0] < 60 && pixel[1] < 60) ++red;
      if (pixel[0] > 150 && pixel[2] < 60) ++blue;
    }
  }
  EXPECT_GT(red, 100);
  EXPECT_GT(blue, 100);
  std::filesystem::remove(path);

  const auto refused = write_fit_plot(*fit, path, 10, 10);
  EXPECT_FALSE(refused.has_value());
  const auto unwritable = write_fit_plot(*fit, "/nonexistent-dir/plot.png", 640, 480);
  EXPECT_FALSE(unwritable.has_value());
}

}  // namespace
}  // namespace firetrack::app::calibration
