// The visible view's light and the mode the landing is found in
// (light_mode.hpp).

#include "firetrack/control/light_mode.hpp"

#include <array>

namespace firetrack::control {
namespace {

constexpr std::array<std::string_view, kViewModeCount> kViewModeNames{"daylight", "illuminated",
                                                                      "flame_only"};
constexpr int kSampleStepPx = 8;
// A frame exposed within this of the illuminator going off may still hold
// its light (the exposure, a rolling shutter's last rows).
constexpr double kAfterSwitchOffS = 0.1;

}  // namespace

std::string_view name(ViewMode mode) {
  const auto index = static_cast<std::size_t>(mode);
  return index < kViewModeNames.size() ? kViewModeNames[index] : std::string_view("unknown");
}

const config::Tables<IlluminatorConfig>& illuminator_tables() {
  using Illuminator = IlluminatorConfig;
  static const config::Tables<Illuminator> tables{config::table<Illuminator>(
      "", "docs/configuration.md",
      config::Keys<Illuminator>{
          config::boolean("present", &Illuminator::present,
                          "an IR illuminator beside the camera, switched on while the landing is "
                          "looked for at low light; its line is [devices.gpio.illuminator]"),
          config::boolean("active_high", &Illuminator::active_high,
                          "its output's level that switches it on"),
      },
      [](const Illuminator& illuminator) -> const Illuminator& { return illuminator; })};
  return tables;
}

double mean_grey(const hal::Frame& frame) {
  if (frame.data == nullptr || frame.width_px <= 0 || frame.height_px <= 0) return 0.0;
  const int channels = frame.format == hal::PixelFormat::bgr8 ? 3 : 1;
  double sum = 0.0;
  long long samples = 0;
  for (int y = kSampleStepPx / 2; y < frame.height_px; y += kSampleStepPx) {
    const std::uint8_t* row = frame.data + static_cast<std::ptrdiff_t>(y) * frame.stride_bytes;
    for (int x = kSampleStepPx / 2; x < frame.width_px; x += kSampleStepPx) {
      const std::uint8_t* pixel = row + static_cast<std::ptrdiff_t>(x) * channels;
      int value = 0;
      for (int c = 0; c < channels; ++c) value += pixel[c];
      sum += static_cast<double>(value) / channels;
      ++samples;
    }
  }
  return samples > 0 ? sum / static_cast<double>(samples) : 0.0;
}

bool wants_landing_view(SupervisorState state) {
  return state == SupervisorState::compensate || state == SupervisorState::spray_track ||
         state == SupervisorState::soak;
}

void LightMode::observe_visible(const hal::Frame& frame) {
  if (on_) return;  // lit by it: says nothing of the light without it
  if (off_since_ && frame.captured < *off_since_ + hal::from_seconds(kAfterSwitchOffS)) return;
  const double mean = mean_grey(frame);
  last_mean_grey_ = mean;
  low_light_ = mean < light_.dark_mean_grey;
}

void LightMode::update(SupervisorState state, hal::Timestamp now) {
  if (!wants_landing_view(state)) {
    switch_off(now);
    low_light_.reset();
    aimed_at_m.reset();
    blind_ = false;
    searching_since_.reset();
    if (state == SupervisorState::idle) mode_ = ViewMode::daylight;
    return;
  }
  if (!low_light_) return;  // not judged yet: as it was
  if (!*low_light_) {
    mode_ = ViewMode::daylight;
    return;
  }
  if (illuminator_.present && can_illuminate_) {
    on_ = true;
    // Lit but blind: the water is aimed from the flame, as without one.
    mode_ = blind_ ? ViewMode::flame_only : ViewMode::illuminated;
  } else {
    mode_ = ViewMode::flame_only;
  }
}

void LightMode::landing_search(bool found, hal::Timestamp now, double blind_after_s) {
  if (!on_) return;
  if (found || !searching_since_) searching_since_ = now;
  if (found) {
    blind_ = false;
    return;
  }
  if (now - *searching_since_ >= hal::from_seconds(blind_after_s)) blind_ = true;
}

void LightMode::illuminator_failed(hal::Timestamp now) {
  switch_off(now);
  lost_ = true;
  can_illuminate_ = false;
  blind_ = false;
  searching_since_.reset();
  if (mode_ == ViewMode::illuminated) mode_ = ViewMode::flame_only;
}

void LightMode::switch_off(hal::Timestamp now) {
  if (on_) off_since_ = now;
  on_ = false;
}

}  // namespace firetrack::control
