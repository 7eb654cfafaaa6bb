// The [vision] tables: the detectors' thresholds, each key described once
// (docs/vision.md explains what they do), and the rules across them.

#include "firetrack/app/config/vision_section.hpp"

namespace firetrack::app {

namespace {

using config::Keys;
using config::NumberRange;

const NumberRange kShare = NumberRange::between(0.0, 1.0);

Keys<vision::FlameDetectorParams> flame_keys() {
  using Flame = vision::FlameDetectorParams;
  return {
      config::integer("reduction", &Flame::reduction, 1, 4, "",
                      "blobs are found on a copy reduced by this factor"),
      config::number("threshold_sigmas", &Flame::threshold_sigmas, NumberRange::positive(50.0), "",
                     "threshold: background plus this many robust sigmas"),
      config::integer("min_threshold_grey", &Flame::min_threshold_grey, 1, 254, "grey",
                      "the threshold never below this"),
      config::integer("max_threshold_grey", &Flame::max_threshold_grey, 1, 254, "grey",
                      "nor above this"),
      config::number("min_area_px_at_720p", &Flame::min_area_px_at_720p, NumberRange::positive(1e6),
                     "px", "smallest blob, at 720 rows (scaled)"),
      config::number("max_area_fraction", &Flame::max_area_fraction, NumberRange::positive(1.0), "",
                     "largest blob, as a share of the frame"),
      config::integer("min_peak_grey", &Flame::min_peak_grey, 1, 255, "grey",
                      "a blob's brightest pixel at least this"),
      config::number("min_mean_contrast_grey", &Flame::min_mean_contrast_grey,
                     NumberRange::between(0.0, 255.0), "grey",
                     "a blob's mean at least this above the background"),
      config::number("min_fill_ratio", &Flame::min_fill_ratio, kShare, "",
                     "a blob's area over its bounding box at least this"),
      config::number("min_aspect_ratio", &Flame::min_aspect_ratio, NumberRange::positive(100.0), "",
                     "a blob's height over width at least this"),
      config::number("max_aspect_ratio", &Flame::max_aspect_ratio, NumberRange::positive(100.0), "",
                     "and at most this"),
  };
}

Keys<vision::FlameTrackerParams> tracker_keys() {
  using Tracker = vision::FlameTrackerParams;
  return {
      config::integer("confirm_hits", &Tracker::confirm_hits, 2, 64, "frames",
                      "N: a flame is confirmed when seen in N of the last M frames"),
      config::integer("window_frames", &Tracker::window_frames, 2, 64, "frames", "M"),
      config::number("match_distance_fraction", &Tracker::match_distance_fraction,
                     NumberRange::positive(1.0), "",
                     "a detection within this share of the diagonal continues a track"),
      config::number("position_tolerance_fraction", &Tracker::position_tolerance_fraction,
                     NumberRange::positive(1.0), "",
                     "a confirmed flame's base may wander this share of the diagonal"),
      config::boolean("require_flicker", &Tracker::require_flicker,
                      "a flame must flicker to be confirmed"),
      config::number(
          "min_flicker", &Tracker::min_flicker, NumberRange::between(0.0, 10.0), "",
          "the least coefficient of variation of the radiant sum that counts as flicker"),
  };
}

Keys<vision::LandingDetectorParams> jet_keys() {
  using Jet = vision::LandingDetectorParams;
  return {
      config::integer("reduction", &Jet::reduction, 1, 4, "",
                      "the jet is binarised on a copy reduced by this factor"),
      config::number("threshold_sigmas", &Jet::threshold_sigmas, NumberRange::positive(50.0), "",
                     "threshold: median plus this many robust sigmas"),
      config::number("min_contrast_grey", &Jet::min_contrast_grey, NumberRange::between(1.0, 254.0),
                     "grey", "and at least this above the median"),
      config::number("nozzle_search_fraction", &Jet::nozzle_search_fraction,
                     NumberRange::positive(1.0), "",
                     "the jet region starts within this share of the diagonal from the nozzle"),
      config::number("min_length_fraction", &Jet::min_length_fraction, NumberRange::positive(1.0),
                     "", "and is at least this share of the diagonal long"),
      config::number("min_elongation", &Jet::min_elongation, NumberRange::between(1.0, 1000.0), "",
                     "and at least this elongated (length over mean width)"),
      config::integer("window_half_width_px_at_720p", &Jet::window_half_width_px_at_720p, 1, 30,
                      "px", "the trace's window half-width, at 720 rows (scaled)"),
      config::integer("along_average_px", &Jet::along_average_px, 1, 31, "px",
                      "grey and colour averaged over this many pixels along the trace"),
      config::integer("end_test_step", &Jet::end_test_step, 1, 20, "",
                      "eq 12's step: M_i compared with M_(i+step)"),
      config::number("end_threshold", &Jet::end_threshold, NumberRange::positive(1000.0), "",
                     "Td: the coherent jet ends where T1 reaches it"),
      config::integer("end_confirm_steps", &Jet::end_confirm_steps, 1, 20, "",
                      "steps T1 must stay at or above Td to end the coherent jet"),
      config::number("water_contrast_grey", &Jet::water_contrast_grey,
                     NumberRange::between(1.0, 254.0), "grey",
                     "water is at least this above the local ground"),
      config::number("max_red_over_blue", &Jet::max_red_over_blue, NumberRange::between(0.0, 255.0),
                     "grey", "and not fire-coloured: red at most this above blue"),
      config::number("band_half_width_fraction", &Jet::band_half_width_fraction,
                     NumberRange::positive(0.5), "",
                     "the band searched across the trace, share of the diagonal either side"),
      config::number("max_gap_fraction", &Jet::max_gap_fraction, NumberRange::positive(1.0), "",
                     "the trace gives up after this share of the scan without water"),
      config::number("splash_width_factor", &Jet::splash_width_factor,
                     NumberRange::between(1.0, 100.0), "",
                     "a splash is at least this many jet widths across"),
      config::number("min_splash_width_px_at_720p", &Jet::min_splash_width_px_at_720p,
                     NumberRange::positive(720.0), "px",
                     "and at least this wide, at 720 rows (scaled)"),
      config::number("droplet_contrast_share", &Jet::droplet_contrast_share, kShare, "",
                     "a droplet has at least this share of the jet's contrast"),
      config::number("droplet_ground_sigmas", &Jet::droplet_ground_sigmas,
                     NumberRange::between(0.0, 50.0), "",
                     "and at least this many robust sigmas of the ground's texture"),
      config::number("corridor_growth", &Jet::corridor_growth, NumberRange::between(0.0, 2.0), "",
                     "the corridor of the walk widens by this per pixel walked"),
      config::number("corridor_max_jet_widths", &Jet::corridor_max_jet_widths,
                     NumberRange::positive(50.0), "",
                     "to at most this many jet widths either side"),
      config::number("walk_gap_jet_widths", &Jet::walk_gap_jet_widths, NumberRange::positive(100.0),
                     "", "this many jet widths without water end the walk"),
      config::number("walk_gap_px_at_720p", &Jet::walk_gap_px_at_720p, NumberRange::positive(720.0),
                     "px", "and at least this many pixels, at 720 rows (scaled)"),
      config::number("max_splash_radius_px_at_720p", &Jet::max_splash_radius_px_at_720p,
                     NumberRange::positive(720.0), "px",
                     "larger splashes are not reported, at 720 rows (scaled)"),
      config::number("min_splash_contrast_grey", &Jet::min_splash_contrast_grey,
                     NumberRange::between(0.0, 254.0), "grey",
                     "a splash's mean contrast at least this above the ground's median plus 10"),
      config::number("min_splash_coverage", &Jet::min_splash_coverage, kShare, "",
                     "at least this share of the splash's disc above that"),
      config::number("max_splash_jet_contrast", &Jet::max_splash_jet_contrast, kShare, "",
                     "a splash's mean at most this share of the jet's contrast"),
      config::number("min_stream_share", &Jet::min_stream_share, kShare, "",
                     "the arriving stream at least this share of the water in the splash"),
      config::number("max_stream_share", &Jet::max_stream_share, kShare, "", "and at most this"),
      config::number("min_confidence", &Jet::min_confidence, kShare, "",
                     "a landing point is reported at or above this confidence"),
      config::number("direction_trace_min_ridge_grey", &Jet::direction_trace_min_ridge_grey,
                     NumberRange::between(0.0, 255.0), "grey",
                     "where no jet region starts at the nozzle, the trace along the jet's own "
                     "direction: its crest at least this above both sides (0 turns it off)"),
  };
}

Keys<vision::WaterOffReferenceParams> reference_keys() {
  using Reference = vision::WaterOffReferenceParams;
  return {
      config::integer("frames", &Reference::frames, 0, 25, "frames",
                      "water-off frames kept before the valve opens (0: single images only)"),
      config::number("max_wait_s", &Reference::max_wait_s, NumberRange::between(0.0, 5.0), "s",
                     "the valve waits at most this for them"),
      config::number("still_deg", &Reference::still_deg, NumberRange::between(0.0, 5.0), "deg",
                     "frames within this of the newest orientation are the same view"),
      config::number("max_turn_deg", &Reference::max_turn_deg, NumberRange::between(0.0, 45.0),
                     "deg", "a view turned more than this since the reference drops it"),
      config::number("min_overlap", &Reference::min_overlap, kShare, "",
                     "a turned reference covering less of the frame than this is dropped"),
      config::integer("window_frames", &Reference::window_frames, 1, 64, "frames",
                      "the landing point is the median over this many frames"),
  };
}

}  // namespace

const config::Tables<VisionConfig>& vision_tables() {
  static const config::Tables<VisionConfig> tables{
      config::table<VisionConfig>("flame", "docs/configuration.md", flame_keys(),
                                  &VisionConfig::flame),
      config::table<VisionConfig>("tracker", "docs/configuration.md", tracker_keys(),
                                  &VisionConfig::tracker),
      config::table<VisionConfig>("jet", "docs/configuration.md", jet_keys(), &VisionConfig::jet),
      config::table<VisionConfig>("reference", "docs/configuration.md", reference_keys(),
                                  &VisionConfig::reference),
  };
  return tables;
}

std::vector<config::KeyProblem> validate(const VisionConfig& vision) {
  std::vector<config::KeyProblem> problems = config::check_tables(vision_tables(), vision);
  if (vision.flame.max_threshold_grey < vision.flame.min_threshold_grey) {
    problems.push_back({"flame.max_threshold_grey", "must not be below min_threshold_grey"});
  }
  if (vision.flame.max_aspect_ratio <= vision.flame.min_aspect_ratio) {
    problems.push_back({"flame.max_aspect_ratio", "must be greater than min_aspect_ratio"});
  }
  if (const std::string problem = vision::validate(vision.tracker); !problem.empty()) {
    problems.push_back({"tracker.confirm_hits", problem});
  }
  if (!(vision.jet.max_stream_share > vision.jet.min_stream_share)) {
    problems.push_back({"jet.max_stream_share", "must be greater than min_stream_share"});
  }
  return problems;
}

}  // namespace firetrack::app
