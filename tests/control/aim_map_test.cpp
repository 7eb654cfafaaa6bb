// The aim map: learning, interpolation and its bound (control::AimMap),
// its file (app::AimMapStore) and its configuration ([control.aim_map]).

#include "firetrack/control/aim_map.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "firetrack/app/calibration/aim_map_store.hpp"
#include "firetrack/app/config/config.hpp"
#include "firetrack/config/config_error.hpp"

namespace firetrack {
namespace {

using control::AimMap;
using control::AimMapConfig;
using geometry::JointAngles;

// A ground point at an azimuth (deg, from +x) and a ground range (m).
Eigen::Vector2d polar(double azimuth_deg, double range_m) {
  const double radians = azimuth_deg * M_PI / 180.0;
  return {range_m * std::cos(radians), range_m * std::sin(radians)};
}

TEST(AimMap, AnEmptyMapCorrectsNothing) {
  const AimMap map;
  const JointAngles correction = map.lookup(polar(45.0, 49.5));
  EXPECT_EQ(correction.theta1_deg, 0.0);
  EXPECT_EQ(correction.theta2_deg, 0.0);
}

TEST(AimMap, ALearnedShotCorrectsTheNextFirstShotAtTheBinsCentre) {
  AimMap map;  // 10 deg by 5 m bins
  map.learn(polar(45.0, 47.5), {0.2, 1.4});
  ASSERT_EQ(map.bins().size(), 1u);
  EXPECT_EQ(map.bins()[0].azimuth_index, 22);  // (45 + 180) / 10
  EXPECT_EQ(map.bins()[0].range_index, 9);     // 47.5 / 5
  const JointAngles correction = map.lookup(polar(45.0, 47.5));
  EXPECT_NEAR(correction.theta1_deg, 0.2, 1e-12);
  EXPECT_NEAR(correction.theta2_deg, 1.4, 1e-12);
}

TEST(AimMap, ABinReachesOneBinAroundItsCentreAndNoFurther) {
  AimMap map;
  map.learn(polar(45.0, 47.5), {0.0, 1.0});
  // Across the range edge (50 m) into the next, empty bin: the lone bin
  // still answers, since the weights are normalised over the bins present.
  EXPECT_NEAR(map.lookup(polar(45.0, 50.5)).theta2_deg, 1.0, 1e-12);
  // A bin's width from its centre: nothing.
  EXPECT_EQ(map.lookup(polar(45.0, 52.6)).theta2_deg, 0.0);
  EXPECT_EQ(map.lookup(polar(56.0, 47.5)).theta2_deg, 0.0);
}

TEST(AimMap, NeighbouringBinsInterpolateBilinearly) {
  AimMap map;
  map.learn(polar(45.0, 47.5), {0.0, 1.0});
  map.learn(polar(45.0, 52.5), {0.0, 3.0});
  // A quarter of the way from the first centre to the second.
  EXPECT_NEAR(map.lookup(polar(45.0, 48.75)).theta2_deg, 1.5, 1e-9);
  EXPECT_NEAR(map.lookup(polar(45.0, 50.0)).theta2_deg, 2.0, 1e-9);
}

TEST(AimMap, AzimuthBinsWrapAroundTheTurn) {
  AimMap map;
  map.learn(polar(179.0, 20.0), {0.5, 0.0});  // the last bin, [170, 180)
  EXPECT_EQ(map.bins()[0].azimuth_index, 35);
  // Just past -180 deg the same bin's centre (175 deg) lies 6 deg away.
  EXPECT_NEAR(map.lookup(polar(-179.0, 22.5)).theta1_deg, 0.5, 1e-12);
}

TEST(AimMap, TheCorrectionsSizeIsBoundedKeepingItsDirection) {
  AimMapConfig config;
  config.max_correction_deg = 2.0;
  AimMap map(config);
  map.learn(polar(10.0, 30.0), {-7.0, 5.0});
  const JointAngles correction = map.lookup(polar(10.0, 30.0));
  // Not 2 per joint (2.83 together): 2 in all, in the learned direction.
  EXPECT_NEAR(std::hypot(correction.theta1_deg, correction.theta2_deg), 2.0, 1e-12);
  EXPECT_NEAR(correction.theta1_deg / correction.theta2_deg, -7.0 / 5.0, 1e-12);
  // Within the bound nothing is scaled.
  map.learn(polar(10.0, 130.0), {1.2, -1.5});
  EXPECT_DOUBLE_EQ(map.lookup(polar(10.0, 130.0)).theta1_deg, 1.2);
  EXPECT_DOUBLE_EQ(map.lookup(polar(10.0, 130.0)).theta2_deg, -1.5);
  // What was learned is kept unclamped: the bound is on its use.
  EXPECT_DOUBLE_EQ(map.bins()[0].delta_theta2_deg, 5.0);
}

TEST(AimMap, ARunningMeanWhoseWeightIsCapped) {
  AimMapConfig config;
  config.max_weight_samples = 2;
  AimMap map(config);
  const Eigen::Vector2d at = polar(0.0, 12.5);
  map.learn(at, {0.0, 1.0});
  map.learn(at, {0.0, 3.0});  // weight 1/2: the mean, 2
  EXPECT_NEAR(map.lookup(at).theta2_deg, 2.0, 1e-12);
  map.learn(at, {0.0, 3.0});  // capped at 1/2, not 1/3: 2.5
  EXPECT_NEAR(map.lookup(at).theta2_deg, 2.5, 1e-12);
  EXPECT_EQ(map.bins()[0].samples, 3);
}

TEST(AimMap, ABinIsUsedOnlyOnceItHasMinSamples) {
  AimMapConfig config;
  config.min_samples = 2;
  AimMap map(config);
  const Eigen::Vector2d at = polar(0.0, 12.5);
  map.learn(at, {0.0, 1.0});
  EXPECT_EQ(map.lookup(at).theta2_deg, 0.0);
  map.learn(at, {0.0, 1.0});
  EXPECT_NEAR(map.lookup(at).theta2_deg, 1.0, 1e-12);
}

TEST(AimMap, ResetForgetsAndDisabledNeitherLearnsNorCorrects) {
  AimMap map;
  map.learn(polar(0.0, 12.5), {0.0, 1.0});
  map.reset();
  EXPECT_TRUE(map.empty());
  AimMapConfig config;
  config.enabled = false;
  AimMap disabled(config);
  disabled.learn(polar(0.0, 12.5), {0.0, 1.0});
  EXPECT_TRUE(disabled.empty());
  disabled.restore({{18, 2, 0.0, 1.0, 1}});
  EXPECT_EQ(disabled.lookup(polar(0.0, 12.5)).theta2_deg, 0.0);
}

TEST(AimMap, RestoreRejectsBinsThatCannotBe) {
  AimMap map;
  EXPECT_THROW(map.restore({{36, 0, 0.0, 0.0, 1}}), std::invalid_argument);  // beyond the turn
  EXPECT_THROW(map.restore({{0, -1, 0.0, 0.0, 1}}), std::invalid_argument);
  EXPECT_THROW(map.restore({{0, 0, 0.0, 0.0, 0}}), std::invalid_argument);
  EXPECT_THROW(map.restore({{0, 0, NAN, 0.0, 1}}), std::invalid_argument);
  EXPECT_THROW(map.restore({{0, 0, 0.0, 0.0, 1}, {0, 0, 1.0, 0.0, 1}}), std::invalid_argument);
  EXPECT_TRUE(map.empty());
  AimMapConfig bad;
  bad.range_bin_m = 0.0;
  EXPECT_THROW(AimMap{bad}, std::invalid_argument);
}

class AimMapFile : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_ = std::filesystem::temp_directory_path() /
              ("aim_map_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
               "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(folder_);
    std::filesystem::create_directories(folder_);
  }
  void TearDown() override { std::filesystem::remove_all(folder_); }
  void write(const std::string& text) { std::ofstream(path()) << text; }
  std::filesystem::path path() const { return folder_ / "aim_map.json"; }

  std::filesystem::path folder_;
};

TEST_F(AimMapFile, AMissingFileIsAnEmptyMapWithoutAWarning) {
  const app::LoadedAimMap loaded = app::AimMapStore(path(), {}).load();
  EXPECT_TRUE(loaded.map.empty());
  EXPECT_FALSE(loaded.warning);
}

TEST_F(AimMapFile, WhatIsSavedLoadsTheSame) {
  AimMap map;
  map.learn(polar(45.0, 47.5), {0.25, 1.5});
  map.learn(polar(-90.0, 10.0), {-0.5, 0.75});
  const app::AimMapStore store(path(), {});
  store.save(map);
  const app::LoadedAimMap loaded = store.load();
  ASSERT_FALSE(loaded.warning) << *loaded.warning;
  ASSERT_EQ(loaded.map.bins().size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(loaded.map.bins()[i].azimuth_index, map.bins()[i].azimuth_index);
    EXPECT_EQ(loaded.map.bins()[i].range_index, map.bins()[i].range_index);
    EXPECT_DOUBLE_EQ(loaded.map.bins()[i].delta_theta1_deg, map.bins()[i].delta_theta1_deg);
    EXPECT_DOUBLE_EQ(loaded.map.bins()[i].delta_theta2_deg, map.bins()[i].delta_theta2_deg);
    EXPECT_EQ(loaded.map.bins()[i].samples, map.bins()[i].samples);
  }
}

TEST_F(AimMapFile, TheLearnedJetIsSavedBesideTheBinsAndLoadsTheSame) {
  AimMap map;
  map.learn(polar(45.0, 47.5), {0.25, 1.5});
  app::StoredJet jet;
  jet.shots = {{{45.0, 74.0}, {27.7, 27.8}}, {{45.5, 81.25}, {31.0, 31.5}}};
  jet.drag_per_m = 0.024612345678;
  jet.nozzle_velocity_coefficient = 0.9101;
  const app::AimMapStore store(path(), {});
  store.save(map, jet);
  const app::LoadedAimMap loaded = store.load();
  ASSERT_FALSE(loaded.warning) << *loaded.warning;
  ASSERT_EQ(loaded.map.bins().size(), 1u);
  ASSERT_EQ(loaded.jet.shots.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(loaded.jet.shots[i].command.theta1_deg, jet.shots[i].command.theta1_deg);
    EXPECT_EQ(loaded.jet.shots[i].command.theta2_deg, jet.shots[i].command.theta2_deg);
    EXPECT_EQ(loaded.jet.shots[i].landing_m, jet.shots[i].landing_m);
  }
  // Exactly: the daemon compares the stored fit with a fit of the same pairs.
  EXPECT_EQ(loaded.jet.drag_per_m, jet.drag_per_m);
  EXPECT_EQ(loaded.jet.nozzle_velocity_coefficient, jet.nozzle_velocity_coefficient);
}

TEST_F(AimMapFile, AVersion1FileLoadsWithNoLearnedJet) {
  write(R"({"format": "firetrack-aim-map", "version": 1, "azimuth_bin_deg": 10, "range_bin_m": 5,
            "bins": [{"azimuth_index": 22, "range_index": 9, "delta_theta1_deg": 0.01,
                      "delta_theta2_deg": 1.2, "samples": 3}]})");
  const app::LoadedAimMap loaded = app::AimMapStore(path(), {}).load();
  ASSERT_FALSE(loaded.warning) << *loaded.warning;
  EXPECT_EQ(loaded.map.bins().size(), 1u);
  EXPECT_TRUE(loaded.jet.shots.empty());
  EXPECT_FALSE(loaded.jet.drag_per_m);
}

// The bins are what the aim lacked under the compensation they were learned
// with: after a new fit-compensation fragment they are left out (the fit
// holds what they corrected), and the jet's pairs, which do not depend on
// the compensation, are kept.
TEST_F(AimMapFile, BinsLearnedWithAnotherCompensationAreLeftOutAndThePairsKept) {
  AimMap map;
  map.learn(polar(45.0, 47.5), {0.25, 1.5});
  app::StoredJet jet;
  jet.shots = {{{45.0, 74.0}, {27.7, 27.8}}};
  const app::StoredCompensation shipped{{0.0, 35.0, 50.0}, {0.1, 0.2}};
  app::AimMapStore(path(), {}, shipped).save(map, jet);

  const app::LoadedAimMap same = app::AimMapStore(path(), {}, shipped).load();
  ASSERT_FALSE(same.warning) << *same.warning;
  EXPECT_EQ(same.map.bins().size(), 1u);

  for (const app::StoredCompensation& refitted :
       {app::StoredCompensation{{0.0, 35.0, 50.0}, {0.1, 0.25}},
        app::StoredCompensation{{0.0, 30.0, 50.0}, {0.1, 0.2}},
        app::StoredCompensation{{0.0, 35.0, 50.0, 60.0}, {0.1, 0.2, 0.3}}}) {
    const app::LoadedAimMap other = app::AimMapStore(path(), {}, refitted).load();
    ASSERT_TRUE(other.warning);
    EXPECT_NE(other.warning->find("1 bins of " + path().string()), std::string::npos)
        << *other.warning;
    EXPECT_NE(other.warning->find("another [compensation]"), std::string::npos) << *other.warning;
    EXPECT_TRUE(other.map.empty());
    EXPECT_EQ(other.jet.shots.size(), 1u);
  }
  // A store that names no compensation (the aim-map tool) reads the bins as they are.
  EXPECT_EQ(app::AimMapStore(path(), {}).load().map.bins().size(), 1u);
}

TEST_F(AimMapFile, AVersion2FileKeepsItsBinsUnderAnyCompensation) {
  write(R"({"format": "firetrack-aim-map", "version": 2, "azimuth_bin_deg": 10, "range_bin_m": 5,
            "bins": [{"azimuth_index": 22, "range_index": 9, "delta_theta1_deg": 0.01,
                      "delta_theta2_deg": 1.2, "samples": 3}],
            "jet": {"shots": [], "fitted": null}})");
  const app::LoadedAimMap loaded =
      app::AimMapStore(path(), {}, app::StoredCompensation{{0.0, 90.0}, {0.3}}).load();
  ASSERT_FALSE(loaded.warning) << *loaded.warning;
  EXPECT_EQ(loaded.map.bins().size(), 1u);
}

TEST_F(AimMapFile, SavingReplacesTheWholeFileAndLeavesNoTemporary) {
  const app::AimMapStore store(path(), {});
  AimMap map;
  map.learn(polar(45.0, 47.5), {0.0, 1.0});
  store.save(map);
  map.reset();
  map.learn(polar(0.0, 12.5), {0.0, 2.0});
  store.save(map);
  const app::LoadedAimMap loaded = store.load();
  ASSERT_FALSE(loaded.warning);
  ASSERT_EQ(loaded.map.bins().size(), 1u);
  EXPECT_DOUBLE_EQ(loaded.map.bins()[0].delta_theta2_deg, 2.0);
  int files = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(folder_)) ++files;
  EXPECT_EQ(files, 1);
}

TEST_F(AimMapFile, ALeftoverTemporaryFromACrashDoesNotMatter) {
  const app::AimMapStore store(path(), {});
  AimMap map;
  map.learn(polar(45.0, 47.5), {0.0, 1.0});
  store.save(map);
  // A power cut while writing leaves a half temporary beside the old map.
  std::ofstream(path().string() + ".tmp") << "{\"format\": \"firetr";
  const app::LoadedAimMap loaded = store.load();
  ASSERT_FALSE(loaded.warning);
  EXPECT_EQ(loaded.map.bins().size(), 1u);
  store.save(map);  // and the next save writes over it
  EXPECT_FALSE(std::filesystem::exists(path().string() + ".tmp"));
}

TEST_F(AimMapFile, ACorruptFileIsAnEmptyMapAndAClearWarning) {
  const char* const corrupt[] = {
      "{\"format\": \"firetr",  // cut short
      "[1, 2, 3]",
      R"({"format": "firetrack-aim-map", "version": 4, "azimuth_bin_deg": 10, "range_bin_m": 5,
          "bins": [], "jet": {"shots": [], "fitted": null}, "compensation": null})",
      // Version 3 names the compensation its bins were learned with (null: none).
      R"({"format": "firetrack-aim-map", "version": 3, "azimuth_bin_deg": 10, "range_bin_m": 5,
          "bins": [], "jet": {"shots": [], "fitted": null}})",
      // Version 2 keeps the learned jet beside the bins: without it, or with a
      // pair that is not a number, the file is not used.
      R"({"format": "firetrack-aim-map", "version": 2, "azimuth_bin_deg": 10, "range_bin_m": 5,
          "bins": []})",
      R"({"format": "firetrack-aim-map", "version": 2, "azimuth_bin_deg": 10, "range_bin_m": 5,
          "bins": [], "jet": {"shots": [{"theta1_deg": 45, "theta2_deg": 74, "x_m": null,
                                         "y_m": 27}], "fitted": null}})",
      R"({"format": "firetrack-aim-map", "version": 1, "azimuth_bin_deg": 10, "range_bin_m": 5,
          "bins": [{"azimuth_index": 0, "range_index": 0, "delta_theta1_deg": 0,
                    "delta_theta2_deg": 1, "samples": 0}]})",
      R"({"format": "firetrack-aim-map", "version": 1, "azimuth_bin_deg": 10, "range_bin_m": 5,
          "bins": [{"azimuth_index": 0, "range_index": 0, "delta_theta1_deg": "x",
                    "delta_theta2_deg": 1, "samples": 1}]})",
  };
  for (const char* text : corrupt) {
    write(text);
    const app::LoadedAimMap loaded = app::AimMapStore(path(), {}).load();
    EXPECT_TRUE(loaded.map.empty()) << text;
    ASSERT_TRUE(loaded.warning) << text;
    EXPECT_NE(loaded.warning->find(path().string()), std::string::npos) << *loaded.warning;
    EXPECT_NE(loaded.warning->find("model alone"), std::string::npos) << *loaded.warning;
  }
}

TEST_F(AimMapFile, AMapOfOtherBinSizesIsNotUsed) {
  AimMapConfig coarse;
  coarse.range_bin_m = 10.0;
  AimMap map(coarse);
  map.learn(polar(45.0, 47.5), {0.0, 1.0});
  app::AimMapStore(path(), coarse).save(map);
  const app::LoadedAimMap loaded = app::AimMapStore(path(), {}).load();
  EXPECT_TRUE(loaded.map.empty());
  ASSERT_TRUE(loaded.warning);
  EXPECT_NE(loaded.warning->find("not the configured ones"), std::string::npos) << *loaded.warning;
}

TEST_F(AimMapFile, ResetRemovesTheFile) {
  const app::AimMapStore store(path(), {});
  store.save(AimMap{});
  store.reset();
  EXPECT_FALSE(std::filesystem::exists(path()));
  store.reset();  // already gone: fine
}

TEST_F(AimMapFile, SavingMakesAMissingFolder) {
  // A first run: nothing has made the records' folder the map sits in yet.
  const std::filesystem::path nested = folder_ / "records" / "site" / "aim_map.json";
  AimMap map;
  map.learn(polar(45.0, 47.5), {0.25, 1.5});
  app::AimMapStore(nested, {}).save(map);
  const app::LoadedAimMap loaded = app::AimMapStore(nested, {}).load();
  ASSERT_FALSE(loaded.warning) << *loaded.warning;
  EXPECT_EQ(loaded.map.bins().size(), 1u);
}

TEST_F(AimMapFile, AFolderThatCannotBeMadeIsAnErrorNamingIt) {
  // A file where the folder should be.
  std::ofstream(folder_ / "records") << "not a folder";
  const std::filesystem::path blocked = folder_ / "records" / "aim_map.json";
  try {
    app::AimMapStore(blocked, {}).save(AimMap{});
    FAIL() << "saved under a file";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what())
                  .find("aim map: cannot create the folder " + (folder_ / "records").string()),
              std::string::npos)
        << error.what();
  }
}

const std::string kMinimal = R"([robot]
height_m = 25.0
link_m = 0.6
monitoring_radius_m = 60.0

[camera]
width_px = 1280
height_px = 720
focal_length_m = 0.004
linear_resolution_ppi = 7055.6

[compensation]
slopes = [0.5, 0.1, 0.3, 1.2]

[jet]
pressure_mpa = 0.8
)";

TEST(AimMapConfigSection, DefaultsAndEveryKeyRead) {
  const app::FiretrackConfig defaults = app::parse_config(kMinimal, "site.toml");
  EXPECT_TRUE(defaults.control.aim_map.enabled);
  EXPECT_DOUBLE_EQ(defaults.control.aim_map.max_correction_deg, 3.0);
  const app::FiretrackConfig config = app::parse_config(kMinimal + R"(
[control.aim_map]
enabled = false
azimuth_bin_deg = 15.0
range_bin_m = 4.0
max_correction_deg = 1.5
min_samples = 2
max_weight_samples = 8
)",
                                                        "site.toml");
  const AimMapConfig& aim_map = config.control.aim_map;
  EXPECT_FALSE(aim_map.enabled);
  EXPECT_DOUBLE_EQ(aim_map.azimuth_bin_deg, 15.0);
  EXPECT_DOUBLE_EQ(aim_map.range_bin_m, 4.0);
  EXPECT_DOUBLE_EQ(aim_map.max_correction_deg, 1.5);
  EXPECT_EQ(aim_map.min_samples, 2);
  EXPECT_EQ(aim_map.max_weight_samples, 8);
}

TEST(AimMapConfigSection, BadValuesAndUnknownKeysAreRejected) {
  EXPECT_THROW(app::parse_config(kMinimal + "[control.aim_map]\nmax_correction_deg = 45.0\n", "s"),
               config::ConfigError);
  EXPECT_THROW(app::parse_config(kMinimal + "[control.aim_map]\nmin_samples = 0\n", "s"),
               config::ConfigError);
  EXPECT_THROW(app::parse_config(kMinimal + "[control.aim_map]\nbin_deg = 5.0\n", "s"),
               config::ConfigError);
  // The gate that was removed is named, with why.
  try {
    app::parse_config(kMinimal + "[control.aim_map]\nlearn_within_m = 0.5\n", "s");
    ADD_FAILURE() << "learn_within_m was accepted";
  } catch (const config::ConfigError& error) {
    EXPECT_NE(std::string(error.what()).find("control.aim_map.learn_within_m: no longer used"),
              std::string::npos)
        << error.what();
    EXPECT_EQ(std::string(error.what()).find("learn_within_m: unknown key"), std::string::npos)
        << error.what();
  }
}

}  // namespace
}  // namespace firetrack
