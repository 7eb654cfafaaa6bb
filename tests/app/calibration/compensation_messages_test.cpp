// The compensation's problems in words: numbered from 1 as the
// configuration and the shots file count, each kind saying something of
// its own.

#include "firetrack/app/calibration/compensation_messages.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <limits>
#include <set>

namespace firetrack::app {
namespace {

using geometry::CompensationProblem;
using Kind = CompensationProblem::Kind;
using testing::HasSubstr;

TEST(CompensationMessages, NumberFromOneAsPeopleCount) {
  EXPECT_EQ(describe({.kind = Kind::breakpoints_not_increasing, .index = 2}),
            "breakpoints must increase strictly (breakpoint 3)");
  EXPECT_EQ(describe({.kind = Kind::slope_not_finite, .index = 0}), "slope k1 is not finite");
  EXPECT_EQ(describe({.kind = Kind::shot_not_valid, .index = 3}),
            "shot 4 has a non-finite or negative value");
  EXPECT_THAT(
      describe({.kind = Kind::segment_without_shot, .index = 3, .segment = 3, .from_deg = 60}),
      HasSubstr("beyond 60 deg, so slope k4 cannot be determined"));
  EXPECT_EQ(describe({.kind = Kind::slope_count_wrong, .count = 1, .expected = 2}),
            "needs one slope fewer than breakpoints (3 breakpoints, 1 slopes)");
}

TEST(CompensationMessages, ACrowdedSegmentNamesItsBoundsAndCounts) {
  const CompensationProblem last{.kind = Kind::segment_crowded,
                                 .index = 2,
                                 .segment = 2,
                                 .count = 1,
                                 .expected = 2,
                                 .from_deg = 54.5,
                                 .to_deg = std::numeric_limits<double>::infinity()};
  EXPECT_THAT(describe(last), HasSubstr("segment 3 (54.5 deg and beyond) beside free breakpoint 3 "
                                        "holds the line of sight of 1 shot, fewer than 2"));
  CompensationProblem inner = last;
  inner.segment = 1;
  inner.count = 0;
  inner.from_deg = 45.0;
  inner.to_deg = 54.5;
  EXPECT_THAT(describe(inner), HasSubstr("segment 2 (45 deg to 54.5 deg)"));
  EXPECT_THAT(describe(inner), HasSubstr("0 shots"));
}

TEST(CompensationMessages, EveryKindHasWordsOfItsOwn) {
  std::set<std::string> texts;
  for (int kind = 0; kind <= static_cast<int>(Kind::breakpoint_without_room); ++kind) {
    const std::string text = describe({.kind = static_cast<Kind>(kind)});
    EXPECT_FALSE(text.empty()) << geometry::name(static_cast<Kind>(kind));
    EXPECT_NE(std::string(geometry::name(static_cast<Kind>(kind))), "?");
    texts.insert(text);
  }
  EXPECT_EQ(texts.size(), static_cast<std::size_t>(Kind::breakpoint_without_room) + 1);
}

}  // namespace
}  // namespace firetrack::app
