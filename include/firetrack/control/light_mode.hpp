#pragma once
// Seeing the water at low light. The controller judges the light from the
// visible frames it is handed (their mean grey, metered with the IR
// illuminator off), and decides how the landing is found while it sprays:
// by day in the visible view as it is; at low light with the illuminator
// on, where the installation has one; without one, not at all: the water
// is aimed from the flame's localisation and kept on until the flame goes
// out (flame-only tracking). docs/vision.md, "Night".

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string_view>

#include "firetrack/config/config_keys.hpp"
#include "firetrack/control/supervisor_state.hpp"
#include "firetrack/hal/camera.hpp"
#include "firetrack/hal/clock.hpp"

namespace firetrack::control {

// [illuminator]: an IR illuminator beside the camera, on a digital output
// (its line in [devices.gpio.illuminator] where io = "gpio").
struct IlluminatorConfig {
  bool present = false;
  bool active_high = true;  // the level that switches it on
};

// [illuminator]'s keys (the table's path is "").
const config::Tables<IlluminatorConfig>& illuminator_tables();

// [control.light]: when the visible view is too dark for the landing.
struct LightConfig {
  // A visible frame whose mean grey (0..255, its channels averaged) is
  // below this, taken with the illuminator off, is low light. A camera's
  // auto exposure keeps a lit scene near the middle of the range; at its
  // longest exposure and highest gain a dark one stays far below it.
  double dark_mean_grey = 30.0;
  // Flame-only tracking re-aims once the fire's localised centre has moved
  // this far from the point the water is aimed at.
  double flame_only_reaim_m = 0.3;
  // Lit, but no landing found in the lit view for this long (beyond the
  // water's flight and settling): blind, so flame-only tracking, with the
  // illuminator kept on and the lit view still judged (a landing found
  // there ends it). A far fire beyond the illuminator's reach.
  double blind_after_s = 4.0;
};

enum class ViewMode : std::uint8_t {
  daylight,     // the landing found in the visible view as it is
  illuminated,  // the same with the IR illuminator on
  flame_only,   // low light and no illuminator: aimed from the flame alone
};
inline constexpr std::size_t kViewModeCount = 3;
std::string_view name(ViewMode mode);

// The mean grey of a frame, sampled on a sparse grid (every 8th pixel of
// every 8th row): cheap, and as good as the whole for an exposure's level.
double mean_grey(const hal::Frame& frame);

class LightMode {
 public:
  LightMode(const LightConfig& light, const IlluminatorConfig& illuminator, bool can_illuminate)
      : light_(light), illuminator_(illuminator), can_illuminate_(can_illuminate) {}

  // A visible frame a state trusts: judged where the illuminator has been
  // off since before its capture.
  void observe_visible(const hal::Frame& frame);
  // Once a cycle after the state stepped: the mode and the illuminator for
  // the state now. Only the states that find the landing want the view;
  // every other state (and fault) switches the illuminator off and forgets
  // the judgement, which the next spray makes afresh.
  void update(SupervisorState state, hal::Timestamp now);
  // The safe state and the shutdown: off now, whatever the state.
  void switch_off(hal::Timestamp now);
  // Its output could not be written: from now on as if there were none
  // (flame-only tracking at low light). An aid to the view, not a safety
  // output: its loss is no reason to stop the water.
  void illuminator_failed(hal::Timestamp now);
  bool illuminator_lost() const { return lost_; }

  // While lit: whether the last lit frame judged showed a landing. Blind
  // once none has for `blind_after_s` since the first frame judged (or the
  // last landing); a landing found ends it.
  void landing_search(bool found, hal::Timestamp now, double blind_after_s);
  // Lit but blind: flame-only tracking with the illuminator on.
  bool blind() const { return blind_; }

  ViewMode mode() const { return mode_; }
  bool illuminator_on() const { return on_; }
  // The last judged frame's mean grey, for the status.
  std::optional<double> last_mean_grey() const { return last_mean_grey_; }

  // Flame-only tracking's aim point (the water target it last aimed at);
  // forgotten with the judgement.
  std::optional<Eigen::Vector2d> aimed_at_m;

 private:
  const LightConfig& light_;
  const IlluminatorConfig& illuminator_;
  bool can_illuminate_;
  bool lost_ = false;
  std::optional<bool> low_light_;  // unknown until a frame is judged
  std::optional<double> last_mean_grey_;
  bool on_ = false;
  // When the illuminator last went off (a frame exposed before that was lit).
  std::optional<hal::Timestamp> off_since_;
  ViewMode mode_ = ViewMode::daylight;
  bool blind_ = false;
  std::optional<hal::Timestamp> searching_since_;
};

// The states that find the landing in the visible view while water flows.
bool wants_landing_view(SupervisorState state);

}  // namespace firetrack::control
