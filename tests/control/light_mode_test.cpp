// Judging the light from the visible frames, and what follows from it
// (control::LightMode): the mode the landing is found in and the IR
// illuminator, on only where the view is wanted at low light.

#include "firetrack/control/light_mode.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace firetrack::control {
namespace {

using State = SupervisorState;

// A uniform BGR frame of `grey`, captured at `at_s`.
struct TestFrame {
  TestFrame(int grey, double at_s) : pixels(64 * 48 * 3, static_cast<std::uint8_t>(grey)) {
    frame.data = pixels.data();
    frame.width_px = 64;
    frame.height_px = 48;
    frame.stride_bytes = 64 * 3;
    frame.format = hal::PixelFormat::bgr8;
    frame.captured = hal::Timestamp(hal::from_seconds(at_s));
    frame.filter = hal::FilterPosition::visible;
  }
  std::vector<std::uint8_t> pixels;
  hal::Frame frame;
};

hal::Timestamp at(double seconds) { return hal::Timestamp(hal::from_seconds(seconds)); }

// An illuminator present and wired active high.
constexpr IlluminatorConfig kIlluminator{true, true};

// A dark frame (mean grey 12, below the default threshold) seen at 1 s, then
// spraying: the mode judged at low light.
void dark_while_spraying(LightMode& mode) {
  mode.observe_visible(TestFrame(12, 1.0).frame);
  mode.update(State::spray_track, at(1.0));
}

TEST(LightMode, TheMeanGreyIsTheFramesMeanOverItsChannels) {
  TestFrame frame(0, 0.0);
  for (std::size_t i = 0; i < frame.pixels.size(); i += 3) {
    frame.pixels[i] = 30;       // blue
    frame.pixels[i + 1] = 60;   // green
    frame.pixels[i + 2] = 120;  // red
  }
  EXPECT_DOUBLE_EQ(mean_grey(frame.frame), 70.0);
  // Rows of another level count by their share of the sampled rows.
  for (int y = 0; y < 24; ++y) {
    std::fill_n(frame.pixels.begin() + y * 64 * 3, 64 * 3, std::uint8_t{10});
  }
  EXPECT_DOUBLE_EQ(mean_grey(frame.frame), 40.0);
}

TEST(LightMode, ABrightViewIsDaylightAndLeavesTheIlluminatorOff) {
  const LightConfig light;
  LightMode mode(light, kIlluminator, true);
  mode.observe_visible(TestFrame(95, 1.0).frame);
  mode.update(State::spray_track, at(1.0));
  EXPECT_EQ(mode.mode(), ViewMode::daylight);
  EXPECT_FALSE(mode.illuminator_on());
  EXPECT_DOUBLE_EQ(*mode.last_mean_grey(), 95.0);
}

TEST(LightMode, ADarkViewSwitchesTheIlluminatorOnWhileTheLandingIsLookedFor) {
  const LightConfig light;
  LightMode mode(light, kIlluminator, true);
  // Not judged yet: daylight, off.
  mode.update(State::compensate, at(1.0));
  EXPECT_EQ(mode.mode(), ViewMode::daylight);
  EXPECT_FALSE(mode.illuminator_on());
  mode.observe_visible(TestFrame(12, 1.1).frame);
  mode.update(State::compensate, at(1.1));
  EXPECT_TRUE(mode.illuminator_on());
  EXPECT_EQ(mode.mode(), ViewMode::illuminated);
  // Lit by it, a frame says nothing of the light without it: still on.
  mode.observe_visible(TestFrame(100, 1.2).frame);
  for (const State state : {State::spray_track, State::soak}) {
    mode.update(state, at(1.2));
    EXPECT_TRUE(mode.illuminator_on()) << name(state);
  }
  // Every state that does not look for the landing switches it off.
  for (const State state :
       {State::verify, State::scan, State::locate, State::fault, State::maintenance, State::idle}) {
    LightMode again(light, kIlluminator, true);
    dark_while_spraying(again);
    ASSERT_TRUE(again.illuminator_on());
    again.update(state, at(2.0));
    EXPECT_FALSE(again.illuminator_on()) << name(state);
  }
}

TEST(LightMode, WithoutAnIlluminatorADarkViewIsFlameOnly) {
  const LightConfig light;
  for (const auto& [present, wired] : {std::pair{false, true}, std::pair{true, false}}) {
    const IlluminatorConfig illuminator{present, true};
    LightMode mode(light, illuminator, wired);
    mode.observe_visible(TestFrame(12, 1.0).frame);
    mode.update(State::spray_track, at(1.0));
    EXPECT_EQ(mode.mode(), ViewMode::flame_only) << present << wired;
    EXPECT_FALSE(mode.illuminator_on());
  }
}

TEST(LightMode, TheJudgementIsMadeAfreshAtEachSprayWithTheIlluminatorOff) {
  const LightConfig light;
  LightMode mode(light, kIlluminator, true);
  dark_while_spraying(mode);
  ASSERT_TRUE(mode.illuminator_on());
  mode.update(State::verify, at(5.0));  // off at 5 s
  EXPECT_FALSE(mode.illuminator_on());
  // Dawn: a frame exposed just after it went off may still hold its light
  // and is not judged; one after that is.
  mode.observe_visible(TestFrame(100, 5.05).frame);
  mode.update(State::compensate, at(5.05));
  EXPECT_FALSE(mode.illuminator_on());
  EXPECT_DOUBLE_EQ(*mode.last_mean_grey(), 12.0);
  mode.observe_visible(TestFrame(100, 5.5).frame);
  mode.update(State::compensate, at(5.5));
  EXPECT_FALSE(mode.illuminator_on());
  EXPECT_EQ(mode.mode(), ViewMode::daylight);
}

TEST(LightMode, TheSafeStateSwitchesItOffAtOnce) {
  const LightConfig light;
  LightMode mode(light, kIlluminator, true);
  dark_while_spraying(mode);
  ASSERT_TRUE(mode.illuminator_on());
  mode.switch_off(at(1.5));
  EXPECT_FALSE(mode.illuminator_on());
}

TEST(LightMode, TheThresholdIsTheConfigurations) {
  LightConfig light;
  light.dark_mean_grey = 50.0;
  LightMode mode(light, kIlluminator, true);
  mode.observe_visible(TestFrame(45, 1.0).frame);
  mode.update(State::spray_track, at(1.0));
  EXPECT_TRUE(mode.illuminator_on());
  LightMode brighter(light, kIlluminator, true);
  brighter.observe_visible(TestFrame(55, 1.0).frame);
  brighter.update(State::spray_track, at(1.0));
  EXPECT_FALSE(brighter.illuminator_on());
}

// An illuminator whose output fails is as none: flame-only tracking, and
// it is never switched on again.
TEST(LightMode, AFailedIlluminatorIsAsNone) {
  const LightConfig light;
  LightMode mode(light, kIlluminator, true);
  dark_while_spraying(mode);
  ASSERT_EQ(mode.mode(), ViewMode::illuminated);
  mode.illuminator_failed(at(1.1));
  EXPECT_FALSE(mode.illuminator_on());
  EXPECT_EQ(mode.mode(), ViewMode::flame_only);
  mode.update(State::spray_track, at(1.2));
  EXPECT_FALSE(mode.illuminator_on());
  EXPECT_EQ(mode.mode(), ViewMode::flame_only);
  EXPECT_TRUE(mode.illuminator_lost());
}

// Lit, but no landing in the lit view for blind_after_s: flame-only, the
// illuminator still on; a landing found ends it, and so does the end of
// the spray (the next one is judged afresh).
TEST(LightMode, LitButBlindIsFlameOnlyWithTheIlluminatorOnUntilALandingIsFound) {
  const LightConfig light;
  LightMode mode(light, kIlluminator, true);
  dark_while_spraying(mode);
  ASSERT_EQ(mode.mode(), ViewMode::illuminated);
  // No landing from 1 s on; blind 4 s later, not before.
  for (double t = 1.0; t < 4.95; t += 0.1) {
    mode.landing_search(false, at(t), 4.0);
    mode.update(State::spray_track, at(t));
    ASSERT_EQ(mode.mode(), ViewMode::illuminated) << t;
  }
  mode.landing_search(false, at(5.0), 4.0);
  mode.update(State::spray_track, at(5.0));
  EXPECT_TRUE(mode.blind());
  EXPECT_EQ(mode.mode(), ViewMode::flame_only);
  EXPECT_TRUE(mode.illuminator_on());
  // A landing found in the lit view: the loop again.
  mode.landing_search(true, at(6.0), 4.0);
  mode.update(State::spray_track, at(6.0));
  EXPECT_FALSE(mode.blind());
  EXPECT_EQ(mode.mode(), ViewMode::illuminated);
  // The timer runs from the last landing found: blind again 4 s after it.
  mode.landing_search(false, at(9.9), 4.0);
  EXPECT_FALSE(mode.blind());
  mode.landing_search(false, at(10.0), 4.0);
  mode.update(State::soak, at(10.0));
  EXPECT_EQ(mode.mode(), ViewMode::flame_only);
  // Verify, then the next spray: judged afresh, not blind.
  mode.update(State::verify, at(11.0));
  EXPECT_FALSE(mode.blind());
  mode.observe_visible(TestFrame(12, 12.0).frame);
  mode.update(State::spray_track, at(12.0));
  EXPECT_EQ(mode.mode(), ViewMode::illuminated);
  // Unlit (daylight, or no illuminator), the search counts for nothing.
  const IlluminatorConfig none;
  LightMode unlit(light, none, true);
  dark_while_spraying(unlit);
  unlit.landing_search(false, at(1.0), 4.0);
  unlit.landing_search(false, at(20.0), 4.0);
  EXPECT_FALSE(unlit.blind());
}

TEST(LightMode, EveryModeHasItsName) {
  EXPECT_EQ(name(ViewMode::daylight), "daylight");
  EXPECT_EQ(name(ViewMode::illuminated), "illuminated");
  EXPECT_EQ(name(ViewMode::flame_only), "flame_only");
}

}  // namespace
}  // namespace firetrack::control
