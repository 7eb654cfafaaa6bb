#include "firetrack/app/vision_config.hpp"

#include "table_integers.hpp"

namespace firetrack::app {

namespace {

using config::NumberRange;
using config::TableReader;

void read_flame(TableReader& table, vision::FlameDetectorParams& flame) {
  flame.reduction = read_int(table, "reduction", flame.reduction, 1, 4);
  flame.threshold_sigmas =
      table.number_or("threshold_sigmas", flame.threshold_sigmas, NumberRange::positive(50.0));
  flame.min_threshold_grey =
      read_int(table, "min_threshold_grey", flame.min_threshold_grey, 1, 254);
  flame.max_threshold_grey =
      read_int(table, "max_threshold_grey", flame.max_threshold_grey, 1, 254);
  flame.min_area_px_at_720p =
      table.number_or("min_area_px_at_720p", flame.min_area_px_at_720p, NumberRange::positive(1e6));
  flame.max_area_fraction =
      table.number_or("max_area_fraction", flame.max_area_fraction, NumberRange::positive(1.0));
  flame.min_peak_grey = read_int(table, "min_peak_grey", flame.min_peak_grey, 1, 255);
  flame.min_mean_contrast_grey = table.number_or(
      "min_mean_contrast_grey", flame.min_mean_contrast_grey, NumberRange::between(0.0, 255.0));
  flame.min_fill_ratio =
      table.number_or("min_fill_ratio", flame.min_fill_ratio, NumberRange::between(0.0, 1.0));
  flame.min_aspect_ratio =
      table.number_or("min_aspect_ratio", flame.min_aspect_ratio, NumberRange::positive(100.0));
  flame.max_aspect_ratio =
      table.number_or("max_aspect_ratio", flame.max_aspect_ratio, NumberRange::positive(100.0));
  if (flame.max_threshold_grey < flame.min_threshold_grey) {
    table.report("max_threshold_grey", "must not be below min_threshold_grey");
  }
  if (flame.max_aspect_ratio <= flame.min_aspect_ratio) {
    table.report("max_aspect_ratio", "must be greater than min_aspect_ratio");
  }
  table.reject_unknown_keys();
}

void read_tracker(TableReader& table, vision::FlameTrackerParams& tracker) {
  tracker.confirm_hits = read_int(table, "confirm_hits", tracker.confirm_hits, 2, 64);
  tracker.window_frames = read_int(table, "window_frames", tracker.window_frames, 2, 64);
  tracker.match_distance_fraction = table.number_or(
      "match_distance_fraction", tracker.match_distance_fraction, NumberRange::positive(1.0));
  tracker.position_tolerance_fraction =
      table.number_or("position_tolerance_fraction", tracker.position_tolerance_fraction,
                      NumberRange::positive(1.0));
  tracker.require_flicker = table.boolean_or("require_flicker", tracker.require_flicker);
  tracker.min_flicker =
      table.number_or("min_flicker", tracker.min_flicker, NumberRange::between(0.0, 10.0));
  if (const std::string problem = vision::validate(tracker); !problem.empty()) {
    table.report("confirm_hits", problem);
  }
  table.reject_unknown_keys();
}

void read_jet(TableReader& table, vision::LandingDetectorParams& jet) {
  jet.reduction = read_int(table, "reduction", jet.reduction, 1, 4);
  jet.threshold_sigmas =
      table.number_or("threshold_sigmas", jet.threshold_sigmas, NumberRange::positive(50.0));
  jet.min_contrast_grey =
      table.number_or("min_contrast_grey", jet.min_contrast_grey, NumberRange::between(1.0, 254.0));
  jet.nozzle_search_fraction = table.number_or("nozzle_search_fraction", jet.nozzle_search_fraction,
                                               NumberRange::positive(1.0));
  jet.min_length_fraction =
      table.number_or("min_length_fraction", jet.min_length_fraction, NumberRange::positive(1.0));
  jet.min_elongation =
      table.number_or("min_elongation", jet.min_elongation, NumberRange::between(1.0, 1000.0));
  jet.window_half_width_px_at_720p =
      read_int(table, "window_half_width_px_at_720p", jet.window_half_width_px_at_720p, 1, 30);
  jet.along_average_px = read_int(table, "along_average_px", jet.along_average_px, 1, 31);
  jet.end_test_step = read_int(table, "end_test_step", jet.end_test_step, 1, 20);
  jet.end_threshold =
      table.number_or("end_threshold", jet.end_threshold, NumberRange::positive(1000.0));
  jet.end_confirm_steps = read_int(table, "end_confirm_steps", jet.end_confirm_steps, 1, 20);
  jet.water_contrast_grey = table.number_or("water_contrast_grey", jet.water_contrast_grey,
                                            NumberRange::between(1.0, 254.0));
  jet.max_red_over_blue =
      table.number_or("max_red_over_blue", jet.max_red_over_blue, NumberRange::between(0.0, 255.0));
  jet.band_half_width_fraction = table.number_or(
      "band_half_width_fraction", jet.band_half_width_fraction, NumberRange::positive(0.5));
  jet.max_gap_fraction =
      table.number_or("max_gap_fraction", jet.max_gap_fraction, NumberRange::positive(1.0));
  jet.splash_width_factor = table.number_or("splash_width_factor", jet.splash_width_factor,
                                            NumberRange::between(1.0, 100.0));
  jet.min_splash_width_px_at_720p = table.number_or(
      "min_splash_width_px_at_720p", jet.min_splash_width_px_at_720p, NumberRange::positive(720.0));
  // The walk through the droplets and the splash's checks (docs/vision.md).
  const NumberRange share = NumberRange::between(0.0, 1.0);
  jet.droplet_contrast_share =
      table.number_or("droplet_contrast_share", jet.droplet_contrast_share, share);
  jet.droplet_ground_sigmas = table.number_or("droplet_ground_sigmas", jet.droplet_ground_sigmas,
                                              NumberRange::between(0.0, 50.0));
  jet.corridor_growth =
      table.number_or("corridor_growth", jet.corridor_growth, NumberRange::between(0.0, 2.0));
  jet.corridor_max_jet_widths = table.number_or(
      "corridor_max_jet_widths", jet.corridor_max_jet_widths, NumberRange::positive(50.0));
  jet.walk_gap_jet_widths =
      table.number_or("walk_gap_jet_widths", jet.walk_gap_jet_widths, NumberRange::positive(100.0));
  jet.walk_gap_px_at_720p =
      table.number_or("walk_gap_px_at_720p", jet.walk_gap_px_at_720p, NumberRange::positive(720.0));
  jet.max_splash_radius_px_at_720p =
      table.number_or("max_splash_radius_px_at_720p", jet.max_splash_radius_px_at_720p,
                      NumberRange::positive(720.0));
  jet.min_splash_contrast_grey = table.number_or(
      "min_splash_contrast_grey", jet.min_splash_contrast_grey, NumberRange::between(0.0, 254.0));
  jet.min_splash_coverage = table.number_or("min_splash_coverage", jet.min_splash_coverage, share);
  jet.max_splash_jet_contrast =
      table.number_or("max_splash_jet_contrast", jet.max_splash_jet_contrast, share);
  jet.min_stream_share = table.number_or("min_stream_share", jet.min_stream_share, share);
  jet.max_stream_share = table.number_or("max_stream_share", jet.max_stream_share, share);
  jet.min_confidence = table.number_or("min_confidence", jet.min_confidence, share);
  if (!(jet.max_stream_share > jet.min_stream_share)) {
    table.report("max_stream_share", "must be greater than min_stream_share");
  }
  table.reject_unknown_keys();
}

}  // namespace

void read_vision(TableReader& table, VisionConfig& vision) {
  if (auto flame = table.optional_table("flame")) read_flame(*flame, vision.flame);
  if (auto tracker = table.optional_table("tracker")) read_tracker(*tracker, vision.tracker);
  if (auto jet = table.optional_table("jet")) read_jet(*jet, vision.jet);
  table.reject_unknown_keys();
}

}  // namespace firetrack::app
