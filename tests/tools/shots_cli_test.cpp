// `firetrack-calibrate fit-compensation` run as a commissioning engineer
// runs it: a shots file from a known compensation gives its slopes back as
// JSON, writes the fragment and the plot; bad shots exit 2 naming the line.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "run_process.hpp"

namespace {

using firetrack::testing_support::built_executable;
using firetrack::testing_support::ProcessResult;
using firetrack::testing_support::run_process;
using testing::HasSubstr;

const std::string kSimConfig = std::string(FIRETRACK_SOURCE_DIR) + "/config/sim.toml";
constexpr double kHeightM = 25.0;  // config/sim.toml's robot.height_m

const std::vector<double> kBreakpointsDeg{0.0, 35.0, 50.0, 55.0, 60.0, 65.0};
const std::vector<double> kSlopes{0.1, 0.2, 0.45, 0.25, 1.1};

double compensation_deg(double sight_deg) {
  double total = 0.0;
  for (std::size_t i = 0; i < kSlopes.size(); ++i) {
    const double covered = sight_deg - kBreakpointsDeg[i];
    if (covered <= 0.0) continue;
    const bool last = i + 1 == kSlopes.size();
    total += kSlopes[i] *
             (last ? covered : std::min(covered, kBreakpointsDeg[i + 1] - kBreakpointsDeg[i]));
  }
  return total;
}

std::filesystem::path temp_path(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("firetrack_shots_cli_" + name);
}

// Shots at lines of sight first..last, alternately as landing points and ranges.
std::filesystem::path write_shots(const std::string& name, double first_deg, double last_deg) {
  const auto path = temp_path(name);
  std::ofstream file(path);
  int index = 0;
  for (double sight_deg = first_deg; sight_deg <= last_deg + 1e-9; sight_deg += 1.0, ++index) {
    const double range_m = kHeightM * std::tan(sight_deg * std::numbers::pi / 180.0);
    char text[256];
    if (index % 2 == 0) {
      std::snprintf(text, sizeof text,
                    "[[shot]]\ntheta1_deg = 30.0\ntheta2_deg = %.12f\nx_m = %.12f\ny_m = %.12f\n\n",
                    sight_deg + compensation_deg(sight_deg),
                    range_m * std::cos(std::numbers::pi / 6),
                    range_m * std::sin(std::numbers::pi / 6));
    } else {
      std::snprintf(text, sizeof text,
                    "[[shot]]\ntheta1_deg = 30.0\ntheta2_deg = %.12f\nrange_m = %.12f\n\n",
                    sight_deg + compensation_deg(sight_deg), range_m);
    }
    file << text;
  }
  return path;
}

ProcessResult fit(std::vector<std::string> arguments) {
  arguments.insert(arguments.begin(),
                   {built_executable("firetrack-calibrate"), "fit-compensation"});
  return run_process(arguments);
}

std::string read_text(const std::filesystem::path& path) {
  std::ifstream file(path);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

TEST(ShotsCli, FitsTheKnownSlopesAndWritesFragmentAndPlot) {
  const auto shots = write_shots("good.toml", 5.0, 70.0);
  const auto fragment = temp_path("fragment.toml");
  const auto plot = temp_path("plot.png");
  std::filesystem::remove(fragment);
  std::filesystem::remove(plot);
  const ProcessResult result = fit(
      {"--shots", shots.string(), "--config", kSimConfig, "--breakpoints", "0,35,50,55,60,65",
       "--write-fragment", fragment.string(), "--plot", plot.string(), "--plot-size", "700x500"});
  ASSERT_EQ(result.exit_status, 0) << result.standard_error;
  const auto output = nlohmann::json::parse(result.standard_output);
  const auto slopes = output.at("slopes").get<std::vector<double>>();
  ASSERT_EQ(slopes.size(), kSlopes.size());
  for (std::size_t i = 0; i < kSlopes.size(); ++i) EXPECT_NEAR(slopes[i], kSlopes[i], 1e-6);
  EXPECT_LT(output.at("rms_residual_deg").get<double>(), 1e-6);
  EXPECT_EQ(output.at("shots").size(), 66u);
  EXPECT_TRUE(output.at("shots")[0].contains("residual_m"));
  EXPECT_EQ(output.at("shots")[1].at("line").get<int>(), 7);
  const std::string fragment_text = read_text(fragment);
  EXPECT_EQ(fragment_text, output.at("config_fragment").get<std::string>());
  EXPECT_THAT(fragment_text, HasSubstr("[compensation]\nbreakpoints_deg = [0.0, 35.0, 50.0, 55.0, "
                                       "60.0, 65.0]\nslopes = [0.1, 0.2, 0.45, 0.25, 1.1]\n"));
  // A PNG: its signature, and the size in its header (big-endian at 16).
  const std::string png = read_text(plot);
  ASSERT_GT(png.size(), 24u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  auto be32 = [&](std::size_t at) {
    return (static_cast<unsigned char>(png[at]) << 24) |
           (static_cast<unsigned char>(png[at + 1]) << 16) |
           (static_cast<unsigned char>(png[at + 2]) << 8) | static_cast<unsigned char>(png[at + 3]);
  };
  EXPECT_EQ(be32(16), 700);
  EXPECT_EQ(be32(20), 500);
  std::filesystem::remove(shots);
  std::filesystem::remove(fragment);
  std::filesystem::remove(plot);
}

TEST(ShotsCli, FitsTheBreakpointsWhereAsked) {
  const auto shots = write_shots("knots.toml", 5.0, 70.0);
  const ProcessResult result =
      fit({"--shots", shots.string(), "--config", kSimConfig, "--breakpoints", "0,38,47,55,60,65",
           "--fit-breakpoints", "2,3"});
  ASSERT_EQ(result.exit_status, 0) << result.standard_error;
  const auto output = nlohmann::json::parse(result.standard_output);
  const auto breakpoints = output.at("breakpoints_deg").get<std::vector<double>>();
  ASSERT_EQ(breakpoints.size(), kBreakpointsDeg.size());
  for (std::size_t i = 0; i < kBreakpointsDeg.size(); ++i) {
    EXPECT_NEAR(breakpoints[i], kBreakpointsDeg[i], 0.05) << i;
  }
  const auto slopes = output.at("slopes").get<std::vector<double>>();
  for (std::size_t i = 0; i < kSlopes.size(); ++i) EXPECT_NEAR(slopes[i], kSlopes[i], 1e-3) << i;
  EXPECT_EQ(output.at("start_breakpoints_deg").get<std::vector<double>>(),
            (std::vector<double>{0, 38, 47, 55, 60, 65}));
  EXPECT_GT(output.at("start_rms_residual_deg").get<double>(),
            100.0 * output.at("rms_residual_deg").get<double>());
  std::filesystem::remove(shots);
}

TEST(ShotsCli, FitsEveryBreakpointButTheLastWithAll) {
  const auto shots = write_shots("all_knots.toml", 5.0, 70.0);
  const ProcessResult result =
      fit({"--shots", shots.string(), "--config", kSimConfig, "--breakpoints", "2,37,48,56,59,65",
           "--fit-breakpoints", "all"});
  ASSERT_EQ(result.exit_status, 0) << result.standard_error;
  const auto breakpoints = nlohmann::json::parse(result.standard_output)
                               .at("breakpoints_deg")
                               .get<std::vector<double>>();
  ASSERT_EQ(breakpoints.size(), kBreakpointsDeg.size());
  for (std::size_t i = 1; i + 1 < kBreakpointsDeg.size(); ++i) {
    EXPECT_NEAR(breakpoints[i], kBreakpointsDeg[i], 0.1) << i;
  }
  EXPECT_EQ(breakpoints.back(), 65.0);  // the last is never moved
  std::filesystem::remove(shots);
}

TEST(ShotsCli, AFailedPlotLeavesNoFragment) {
  const auto shots = write_shots("noplot.toml", 5.0, 70.0);
  const auto fragment = temp_path("noplot_fragment.toml");
  std::filesystem::remove(fragment);
  const ProcessResult result =
      fit({"--shots", shots.string(), "--config", kSimConfig, "--breakpoints", "0,35,50,55,60,65",
           "--write-fragment", fragment.string(), "--plot", "/nonexistent/folder/plot.png"});
  EXPECT_EQ(result.exit_status, 2);
  EXPECT_TRUE(result.standard_output.empty());
  EXPECT_FALSE(std::filesystem::exists(fragment));
  std::filesystem::remove(shots);
}

TEST(ShotsCli, RefusesAnEmptySegmentNamingIt) {
  const auto shots = write_shots("low.toml", 5.0, 48.0);
  const ProcessResult result =
      fit({"--shots", shots.string(), "--config", kSimConfig, "--breakpoints", "0,35,50,55"});
  EXPECT_EQ(result.exit_status, 2);
  EXPECT_TRUE(result.standard_output.empty());
  EXPECT_THAT(result.standard_error,
              HasSubstr("segment 3 (slope k3, line of sight 50 deg and beyond) has no shot"));
  std::filesystem::remove(shots);
}

TEST(ShotsCli, RefusesABadShotNamingItsLine) {
  const auto shots = temp_path("bad.toml");
  std::ofstream(shots) << "[[shot]]\ntheta1_deg = 30\ntheta2_deg = 40\nx_m = 10\n";
  const ProcessResult result = fit({"--shots", shots.string(), "--config", kSimConfig});
  EXPECT_EQ(result.exit_status, 2);
  EXPECT_THAT(result.standard_error, HasSubstr(":1"));
  EXPECT_THAT(result.standard_error, HasSubstr("y_m"));
  std::filesystem::remove(shots);
}

TEST(ShotsCli, RefusesBadOptions) {
  const auto shots = write_shots("opts.toml", 5.0, 70.0);
  EXPECT_EQ(
      fit({"--shots", shots.string(), "--config", kSimConfig, "--breakpoints", "0,x"}).exit_status,
      2);
  EXPECT_EQ(
      fit({"--shots", shots.string(), "--config", kSimConfig, "--plot-size", "big"}).exit_status,
      2);
  EXPECT_EQ(fit({"--shots", shots.string()}).exit_status, 2);
  for (const char* bad : {"0", "x", "1.5", "-2"}) {
    const ProcessResult result =
        fit({"--shots", shots.string(), "--config", kSimConfig, "--fit-breakpoints", bad});
    EXPECT_EQ(result.exit_status, 2) << bad;
    EXPECT_THAT(result.standard_error, HasSubstr("--fit-breakpoints")) << bad;
  }
  const ProcessResult last = fit({"--shots", shots.string(), "--config", kSimConfig,
                                  "--breakpoints", "0,35,50,55,60,65", "--fit-breakpoints", "6"});
  EXPECT_EQ(last.exit_status, 2);
  EXPECT_THAT(last.standard_error, HasSubstr("breakpoint 6 is the last"));
  EXPECT_EQ(fit({"--shots", "/nonexistent/shots.toml", "--config", kSimConfig}).exit_status, 2);
  std::filesystem::remove(shots);
}

TEST(ShotsCli, ReportsTheCoveragePerSegmentAndTheShotsFile) {
  // Half degrees, so that no shot sits on a breakpoint.
  const auto shots = write_shots("coverage.toml", 5.5, 70.5);
  const ProcessResult result = fit({"--shots", shots.string(), "--config", kSimConfig});
  ASSERT_EQ(result.exit_status, 0) << result.standard_error;
  const auto output = nlohmann::json::parse(result.standard_output);
  EXPECT_EQ(output.at("shots_file").get<std::string>(), shots.string());
  const auto& coverage = output.at("coverage");
  const auto& segments = coverage.at("segments");
  ASSERT_EQ(segments.size(), 5u);
  // Lines of sight 5.5..34.5, 35.5..49.5, 50.5..54.5, 55.5..59.5 and 60.5..70.5.
  const std::vector<int> counts{30, 15, 5, 5, 11};
  const std::vector<double> spreads{29.0, 14.0, 4.0, 4.0, 10.0};
  int first_shot = 1;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    EXPECT_EQ(segments[i].at("segment").get<int>(), static_cast<int>(i) + 1);
    EXPECT_EQ(segments[i].at("shot_count").get<int>(), counts[i]) << i;
    EXPECT_NEAR(segments[i].at("spread_deg").get<double>(), spreads[i], 1e-6) << i;
    // Numbered from 1, as in the file.
    EXPECT_EQ(segments[i].at("shots")[0].get<int>(), first_shot) << i;
    first_shot += counts[i];
    EXPECT_LT(segments[i].at("rms_residual_m").get<double>(), 1e-6);
  }
  EXPECT_EQ(segments[0].at("to_deg").get<double>(), 35.0);
  EXPECT_TRUE(segments[4].at("to_deg").is_null());
  EXPECT_NEAR(coverage.at("highest_line_of_sight_deg").get<double>(), 70.5, 1e-6);
  EXPECT_EQ(coverage.at("highest_shot").get<int>(), 66);
  EXPECT_NEAR(coverage.at("radius_line_of_sight_deg").get<double>(),
              std::atan(65.0 / kHeightM) * 180.0 / std::numbers::pi, 1e-9);
  EXPECT_EQ(coverage.at("extrapolation_deg").get<double>(), 0.0);
  EXPECT_EQ(coverage.at("max_extrapolation_deg").get<double>(), 2.0);
  EXPECT_EQ(output.at("shots")[0].at("shot").get<int>(), 1);
  EXPECT_TRUE(output.at("warnings").empty());
  std::filesystem::remove(shots);
}

TEST(ShotsCli, RefusesExtrapolationUnlessAllowedAndThenWarns) {
  const auto shots = write_shots("short.toml", 5.0, 62.0);
  const ProcessResult refused = fit({"--shots", shots.string(), "--config", kSimConfig});
  EXPECT_EQ(refused.exit_status, 2);
  EXPECT_TRUE(refused.standard_output.empty());
  EXPECT_THAT(refused.standard_error, HasSubstr("short of the monitoring radius's 68.96"));
  EXPECT_THAT(refused.standard_error, HasSubstr("--allow-extrapolation"));
  const auto plot = temp_path("short.png");
  const ProcessResult allowed = fit({"--shots", shots.string(), "--config", kSimConfig,
                                     "--allow-extrapolation", "--plot", plot.string()});
  ASSERT_EQ(allowed.exit_status, 0) << allowed.standard_error;
  EXPECT_THAT(allowed.standard_error, HasSubstr("warning: the highest shot (shot 58)"));
  const auto output = nlohmann::json::parse(allowed.standard_output);
  EXPECT_EQ(output.at("warnings").size(), 1u);
  EXPECT_NEAR(output.at("coverage").at("extrapolation_deg").get<double>(),
              std::atan(65.0 / kHeightM) * 180.0 / std::numbers::pi - 62.0, 1e-6);
  EXPECT_TRUE(std::filesystem::exists(plot));
  std::filesystem::remove(plot);
  std::filesystem::remove(shots);
}

TEST(ShotsCli, RefusesASegmentWithOneShot) {
  // Lines of sight 5.5..50.5 with breakpoints 0, 35, 50, 55: the last slope
  // runs from 50 deg, and one shot lies there.
  const auto shots = write_shots("thin.toml", 5.5, 50.5);
  const ProcessResult result =
      fit({"--shots", shots.string(), "--config", kSimConfig, "--breakpoints", "0,35,50,55"});
  EXPECT_EQ(result.exit_status, 2);
  EXPECT_TRUE(result.standard_output.empty());
  EXPECT_THAT(result.standard_error,
              HasSubstr("segment 3 (slope k3, line of sight 50 deg and beyond) has only 1 shot "
                        "(shot 46, line of sight 50.5 deg)"));
  // Not let through by --allow-extrapolation, which is about the radius only.
  EXPECT_EQ(fit({"--shots", shots.string(), "--config", kSimConfig, "--breakpoints", "0,35,50,55",
                 "--allow-extrapolation"})
                .exit_status,
            2);
  std::filesystem::remove(shots);
}

TEST(ShotsCli, RefusesANegativeSlope) {
  // Compensation 0.2 per degree up to 30 deg of line of sight, then falling
  // by 0.05 per degree: a slope no real jet has.
  const auto shots = temp_path("falling.toml");
  {
    std::ofstream file(shots);
    for (double sight_deg = 5.0; sight_deg <= 70.0; sight_deg += 1.0) {
      const double compensation_deg =
          sight_deg <= 30.0 ? 0.2 * sight_deg : 6.0 - 0.05 * (sight_deg - 30.0);
      file << "[[shot]]\ntheta1_deg = 30.0\ntheta2_deg = " << sight_deg + compensation_deg
           << "\nrange_m = " << kHeightM * std::tan(sight_deg * std::numbers::pi / 180.0) << "\n\n";
    }
  }
  const ProcessResult result =
      fit({"--shots", shots.string(), "--config", kSimConfig, "--breakpoints", "0,30,90"});
  EXPECT_EQ(result.exit_status, 2);
  EXPECT_TRUE(result.standard_output.empty());
  EXPECT_THAT(result.standard_error, HasSubstr("fitted slope k2 = -0.05"));
  EXPECT_THAT(result.standard_error, HasSubstr("is negative"));
  std::filesystem::remove(shots);
}

}  // namespace
