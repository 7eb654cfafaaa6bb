// The spray pattern over an area fire ([control.sweep]): a front of
// stations from the fire's near edge to its far edge and back, whose
// points' splashes together cover the whole fire; the centre alone where
// one splash does; laid along the line of sight; widened, never narrowed.

#include "firetrack/control/spray_pattern.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <vector>

namespace firetrack::control {
namespace {

// The largest distance from a point of the fire's disc (sampled on a fine
// grid) to the nearest point of the path.
double worst_gap_m(const std::vector<SweepPoint>& path, double fire_radius_m) {
  double worst = 0.0;
  const double step_m = fire_radius_m / 50.0;
  for (double x = -fire_radius_m; x <= fire_radius_m; x += step_m) {
    for (double y = -fire_radius_m; y <= fire_radius_m; y += step_m) {
      if (std::hypot(x, y) > fire_radius_m) continue;
      double nearest = std::numeric_limits<double>::infinity();
      for (const SweepPoint& point : path) {
        nearest = std::min(nearest, std::hypot(x - point.along_m, y - point.across_m));
      }
      worst = std::max(worst, nearest);
    }
  }
  return worst;
}

SweepConfig sweep_config() {
  SweepConfig config;
  config.wetted_radius_m = 1.0;
  config.wetted_radius_per_m = 0.0;
  config.dwell_s = 1.5;
  config.station_s = 12.0;
  config.station_step_share = 0.5;
  return config;
}

hal::Timestamp at(double seconds) { return hal::Timestamp{} + hal::from_seconds(seconds); }

TEST(SweepPath, AFireTheSplashNearlyCoversIsHeldAtItsCentre) {
  // Up to min_radius_share (1.3) wetted radii: the centre alone.
  for (const double fire_m : {0.8, 1.0, 1.3}) {
    const auto path = sweep_path(fire_m, 1.0, sweep_config());
    ASSERT_EQ(path.size(), 1u) << fire_m;
    EXPECT_EQ(path[0].along_m, 0.0);
    EXPECT_EQ(path[0].across_m, 0.0);
  }
  EXPECT_GT(sweep_path(1.31, 1.0, sweep_config()).size(), 1u);
}

TEST(SweepPath, TheSplashesCoverEveryPartOfAWiderFireAndNoneFallsOutside) {
  for (const double wetted_m : {0.7, 1.0, 1.6}) {
    for (const double ratio : {1.35, 1.6, 1.8, 2.5, 3.5, 5.0}) {
      const double fire_m = ratio * wetted_m;
      const auto path = sweep_path(fire_m, wetted_m, sweep_config());
      ASSERT_GT(path.size(), 1u) << fire_m << " m fire, " << wetted_m << " m splash";
      EXPECT_LE(worst_gap_m(path, fire_m), wetted_m * 1.001)
          << fire_m << " m fire, " << wetted_m << " m splash: a part is left dry";
      for (const SweepPoint& point : path) {
        EXPECT_LE(std::hypot(point.along_m, point.across_m), fire_m)
            << fire_m << " m fire, " << wetted_m << " m splash: an aim point off the fire";
      }
    }
  }
}

TEST(SweepPath, TheFrontGoesFromTheNearEdgeToTheFarEdgeAndBack) {
  const auto path = sweep_path(2.5, 1.0, sweep_config());
  ASSERT_GT(path.size(), 1u);
  // Half a wetted radius inside the near edge first, the far edge's half
  // way, then back; each station's points together, the stations in order.
  EXPECT_NEAR(path.front().along_m, -2.0, 1e-9);
  std::vector<std::size_t> stations;
  for (const SweepPoint& point : path) {
    if (stations.empty() || stations.back() != point.station) stations.push_back(point.station);
  }
  const std::size_t far = *std::max_element(stations.begin(), stations.end());
  ASSERT_GE(far, 2u);
  std::vector<std::size_t> expected;
  for (std::size_t k = 0; k <= far; ++k) expected.push_back(k);
  for (std::size_t k = far - 1; k >= 1; --k) expected.push_back(k);
  EXPECT_EQ(stations, expected);
  double far_along_m = -1e9;
  for (const SweepPoint& point : path) far_along_m = std::max(far_along_m, point.along_m);
  EXPECT_NEAR(far_along_m, 2.0, 1e-9);
  // The stations half a wetted radius apart at most along the line of sight.
  std::map<std::size_t, double> along_of;
  for (const SweepPoint& point : path) along_of[point.station] = point.along_m;
  for (std::size_t k = 1; k <= far; ++k) EXPECT_LE(along_of[k] - along_of[k - 1], 0.5 + 1e-9);
}

TEST(SweepPath, EachStationLastsAboutItsTimeAlternatingItsPoints) {
  const SweepConfig config = sweep_config();
  const auto path = sweep_path(2.5, 1.0, config);
  // Sum the dwells of each visit of a station.
  std::vector<double> visit_s;
  std::vector<std::size_t> visit_points;
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (i == 0 || path[i].station != path[i - 1].station) {
      visit_s.push_back(0.0);
      visit_points.push_back(0);
    }
    visit_s.back() += path[i].dwell_s;
    ++visit_points.back();
  }
  for (std::size_t v = 0; v < visit_s.size(); ++v) {
    EXPECT_NEAR(visit_s[v], config.station_s, 0.5 * config.dwell_s * 3.0) << "visit " << v;
  }
  // The middle station spans the fire's width (5 m): four points across,
  // 1.6 wetted radii apart at most, the outer ones half a wetted radius
  // inside the edge, each visited in turn.
  const auto middle = std::find_if(path.begin(), path.end(), [](const SweepPoint& point) {
    return std::abs(point.along_m) < 1e-9;
  });
  ASSERT_NE(middle, path.end());
  EXPECT_NEAR(middle->across_m, -2.0, 1e-9);
  EXPECT_NEAR((middle + 1)->across_m, -2.0 / 3.0, 1e-9);
  EXPECT_NEAR((middle + 3)->across_m, 2.0, 1e-9);
  EXPECT_NEAR((middle + 4)->across_m, -2.0, 1e-9) << "round the points again";
}

TEST(SweepPath, NoPathForNonsense) {
  EXPECT_TRUE(sweep_path(std::nan(""), 1.0, sweep_config()).empty());
  EXPECT_TRUE(sweep_path(-1.0, 1.0, sweep_config()).empty());
  EXPECT_TRUE(sweep_path(2.0, 0.0, sweep_config()).empty());
  SweepConfig no_dwell = sweep_config();
  no_dwell.dwell_s = 0.0;
  EXPECT_TRUE(sweep_path(2.0, 1.0, no_dwell).empty());
}

TEST(SweepPath, TheWettedRadiusGrowsWithRange) {
  SweepConfig config;
  config.wetted_radius_m = 0.4;
  config.wetted_radius_per_m = 0.02;
  EXPECT_DOUBLE_EQ(wetted_radius_at_m(config, 20.0), 0.8);
  EXPECT_DOUBLE_EQ(wetted_radius_at_m(config, 65.0), 1.7);
}

TEST(SprayPattern, LaidAlongTheLineOfSightStartingOnTheNearSide) {
  SprayPattern pattern(sweep_config());
  // A fire 30 m out along y: along the line of sight is +y.
  ASSERT_TRUE(pattern.start(2.5, {0.0, 30.0}, at(10.0)));
  const Eigen::Vector2d first = pattern.offset_m();
  EXPECT_NEAR(first.y(), -2.0, 1e-9) << "the near edge first";
  // Across is to the left of the line of sight: -x here.
  EXPECT_NEAR(first.x(), -pattern.path()[0].across_m, 1e-9);
  EXPECT_NE(pattern.path()[0].across_m, 0.0);
  // The measure dwell holds the first point; then each point its dwell.
  EXPECT_FALSE(pattern.due(at(13.9), 4.0));
  EXPECT_TRUE(pattern.due(at(14.0), 4.0));
  pattern.next(at(14.0));
  EXPECT_EQ(pattern.index(), 1u);
  EXPECT_FALSE(pattern.due(at(15.4), 4.0));
  EXPECT_TRUE(pattern.due(at(15.5), 4.0));
  for (std::size_t i = 1; i < pattern.path().size(); ++i) pattern.next(at(16.0 + i));
  EXPECT_EQ(pattern.index(), 0u) << "round again from the first point";
}

TEST(SprayPattern, NoneWhereOneSplashCoversTheFireOrTheSweepIsOff) {
  SprayPattern pattern(sweep_config());
  EXPECT_FALSE(pattern.start(1.2, {30.0, 0.0}, at(0.0)));
  EXPECT_FALSE(pattern.active());
  EXPECT_EQ(pattern.offset_m(), Eigen::Vector2d::Zero());
  EXPECT_FALSE(pattern.due(at(100.0), 0.0));
  SweepConfig config = sweep_config();
  config.enabled = false;
  SprayPattern off(config);
  EXPECT_FALSE(off.start(3.0, {30.0, 0.0}, at(0.0)));
  EXPECT_FALSE(off.active());
}

TEST(SprayPattern, AFireSeenWiderWidensThePathFromWhereTheFrontIs) {
  SprayPattern pattern(sweep_config());
  ASSERT_TRUE(pattern.start(1.5, {30.0, 0.0}, at(0.0)));
  const std::size_t before = pattern.path().size();
  pattern.widen(1.4, at(1.0));
  EXPECT_EQ(pattern.path().size(), before) << "never narrower";
  EXPECT_DOUBLE_EQ(pattern.fire_radius_m(), 1.5);
  // Out along the front to its middle station.
  while (std::abs(pattern.path()[pattern.index()].along_m) > 1e-9) pattern.next(at(1.0));
  pattern.widen(3.0, at(2.0));
  EXPECT_DOUBLE_EQ(pattern.fire_radius_m(), 3.0);
  EXPECT_GT(pattern.path().size(), before);
  EXPECT_LE(worst_gap_m(pattern.path(), 3.0), 1.001);
  EXPECT_LE(std::abs(pattern.path()[pattern.index()].along_m), 0.25)
      << "the widened front goes on from about where it was";
  EXPECT_GE(pattern.path()[pattern.index() + 1].station, pattern.path()[pattern.index()].station)
      << "and the same way, outward";
}

}  // namespace
}  // namespace firetrack::control
