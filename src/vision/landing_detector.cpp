#include "firetrack/vision/landing_detector.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "grey_frames.hpp"
#include "landing_checks.hpp"
#include "landing_line.hpp"
#include "landing_path.hpp"
#include "landing_region.hpp"
#include "landing_ridge.hpp"
#include "landing_ridge_jet.hpp"
#include "landing_ridge_seeds.hpp"
#include "landing_splash.hpp"
#include "landing_trace.hpp"
#include "landing_workspace.hpp"

namespace firetrack::vision {

namespace {

// A splash candidate: water at least this many jet widths wide across the
// walk's corridor (less than the splash check's splash_width_factor: the
// corridor cuts a small splash's chords).
constexpr double kCandidateWidthFactor = 1.35;
// A jet entering at the frame's edge reaches at least this much deeper
// into the view (at 720 rows, scaled): the direction trace's crest side
// offset, the least width over which a ridge is told from the ground.
constexpr double kEntryDepthPxAt720p = 16.0;

// A region's trace fire-coloured over more than this share of its steps is
// no jet of water.
constexpr double kMaxFireColouredShare = 0.5;

// A near jet's trace runs on into its splash, which may be most of it: the
// stream's width is that of its narrower part, not the trace's median.
constexpr double kShortJetWidthQuantile = 0.25;

void clear_detection(JetDetection& detection) {
  detection.found = false;
  detection.points.clear();
  detection.confidence = 0.0;
  detection.splash_radius_px = 0.0;
  detection.status = LandingStatus::no_jet;
  detection.jet_found = false;
  detection.landing_out_of_view = false;
}

void report_ridge(const detail::RidgeTrace& trace, JetDetection& detection);

// The trace along the jet's own direction, for a frame whose jet the region
// search did not find. Its lengths are those of a 720-row frame, scaled.
detail::RidgeSettings ridge_settings_for(const detail::FrameScales& scales,
                                         const LandingDetectorParams& params) {
  const double scale = scales.rows_scale;
  detail::RidgeSettings settings;
  settings.side_offset_px = std::max(4.0, 16.0 * scale);
  settings.max_cross_shift_px = std::max(1.5, 3.0 * scale);
  settings.min_ridge_grey = params.direction_trace_min_ridge_grey;
  settings.max_gap_px = std::max(8.0, 32.0 * scale);
  settings.start_radius_px = std::max(3.0, 10.0 * scale);
  settings.probe_length_px = std::max(24.0, 100.0 * scale);
  // The jet's water may first show anywhere on the ray its direction was
  // chosen on (its start against the sky when the camera looks high).
  settings.max_first_gap_px = settings.start_radius_px + settings.probe_length_px;
  settings.min_length_px = params.min_length_fraction * scales.diagonal_px;
  return settings;
}

void trace_along_direction(const cv::Mat& grey, const cv::Point2d& nozzle_px,
                           const detail::RidgeSettings& settings, detail::RidgeTrace& trace,
                           JetDetection& detection) {
  detail::trace_ridge(grey, nozzle_px, settings, trace);
  if (!trace.found) return;
  report_ridge(trace, detection);
}

// The direction trace's own report: the jet, and where its water ends or
// leaves the frame.
void report_ridge(const detail::RidgeTrace& trace, JetDetection& detection) {
  detection.found = false;
  detection.confidence = 0.0;
  detection.splash_radius_px = 0.0;
  detection.jet_found = true;
  detection.points.assign(trace.points.begin(), trace.points.end());
  detection.landing_px = trace.end_px;
  detection.splash_centre_px = trace.end_px;
  detection.landing_out_of_view = trace.left_frame;
  if (trace.left_frame) detection.exit_px = trace.end_px;
  detection.status =
      trace.left_frame ? LandingStatus::splash_left_frame : LandingStatus::trace_lost;
}

// Whether the water traced is a jet entering the view, where no landing
// point was found (a splash that passed every check is itself the evidence
// of a jet). Its water must reach min_length_fraction of the diagonal from
// the nozzle, as the region search and the direction trace ask of a jet's
// extent (a short trace into a car's roof or a fire is none). And a jet
// that enters at the frame's edge comes into the view: the camera looks
// along the nozzle, so the water runs from its entry toward the frame's
// inside, never along the edge. Where the nozzle lies within entry_depth_px
// of an edge, some of the water must lie that much deeper inside (a trace
// hugging the top edge follows the horizon's haze or the frame's border).
bool is_jet_entering_view(const JetDetection& detection, const cv::Point2d& nozzle_px,
                          const detail::FrameScales& scales, double min_length_px) {
  const double entry_depth_px = std::max(4.0, kEntryDepthPxAt720p * scales.rows_scale);
  const cv::Size size = scales.frame_size;
  const double nozzle_depth = detail::distance_inside(nozzle_px, size);
  double reach_px = 0.0;
  double deepest = nozzle_depth;
  const auto consider = [&](const cv::Point2d& p) {
    reach_px = std::max(reach_px, cv::norm(p - nozzle_px));
    deepest = std::max(deepest, detail::distance_inside(p, size));
  };
  for (const cv::Point2d& p : detection.points) consider(p);
  consider(detection.landing_px);
  if (detection.landing_out_of_view) consider(detection.exit_px);
  if (reach_px < min_length_px) return false;
  return nozzle_depth >= entry_depth_px || deepest - nozzle_depth >= entry_depth_px;
}

// The walk through the droplets, from the coherent jet's measures.
detail::WalkSettings walk_settings_for(const LandingDetectorParams& params,
                                       const detail::FrameScales& scales,
                                       const detail::CoherentJet& jet, int band_half_width) {
  detail::WalkSettings settings;
  settings.jet_width_px = jet.width_px;
  settings.droplet_contrast_grey =
      std::max(params.water_contrast_grey, params.droplet_contrast_share * jet.contrast_grey);
  settings.droplet_ground_sigmas = params.droplet_ground_sigmas;
  settings.water_contrast_grey = params.water_contrast_grey;
  settings.max_red_over_blue = params.max_red_over_blue;
  settings.band_half_width_px = band_half_width;
  settings.corridor_growth = params.corridor_growth;
  settings.corridor_max_px = std::max(jet.width_px, params.corridor_max_jet_widths * jet.width_px);
  settings.max_gap_px = std::max(params.walk_gap_jet_widths * jet.width_px,
                                 params.walk_gap_px_at_720p * scales.rows_scale);
  settings.max_walk_px = scales.diagonal_px;
  return settings;
}

// The splash's search and size limits, from the coherent jet's width.
detail::SplashSettings splash_settings_for(const LandingDetectorParams& params,
                                           const detail::FrameScales& scales,
                                           const detail::CoherentJet& jet) {
  const double max_radius_px = scales.max_splash_radius_px;
  detail::SplashSettings settings;
  settings.max_radius_px = max_radius_px;
  settings.min_radius_px =
      std::min(max_radius_px, std::max(0.5 * params.min_splash_width_px_at_720p * scales.rows_scale,
                                       0.5 * params.splash_width_factor * jet.width_px));
  settings.min_candidate_width_px = std::max(params.min_splash_width_px_at_720p * scales.rows_scale,
                                             kCandidateWidthFactor * jet.width_px);
  settings.max_red_over_blue = params.max_red_over_blue;
  settings.jet_width_px = jet.width_px;
  return settings;
}

// Eq 14: the landing point minimises |Y - a0 - a1 X|, with the fitted
// parabola for eq 13's line (a bowed jet leaves the line by up to its
// bow). Across the path, the splash's centroid and the path's own
// prediction there err independently and by about as much: their mean.
cv::Point2d landing_point(const detail::SplashFinding& splash, const detail::JetPath& path,
                          double jet_width_px) {
  // Within the prediction's error of the path (the jet's width and 0.15
  // radii), the centre and the path err alike: half way. Further off, the
  // wind has carried mist and spray aside and the water came down on the
  // path: onto it, by twice that the whole way.
  const double near_px = jet_width_px + 0.15 * splash.radius_px;
  const double offset = splash.path_offset_px;
  const double magnitude = std::abs(offset);
  const double kept = magnitude <= near_px
                          ? 0.5 * magnitude
                          : 0.5 * near_px * std::max(0.0, 2.0 - magnitude / near_px);
  const double moved = magnitude > 0.0 ? (magnitude - kept) * (offset / magnitude) : 0.0;
  return splash.centre_px - moved * path.across(splash.along_a);
}

// Why the best splash was not reported.
LandingStatus status_without_landing(const detail::SplashChoice& choice,
                                     const detail::WalkResult& walk, cv::Size frame_size) {
  if (choice.ambiguous) return LandingStatus::ambiguous;
  const double edge = detail::distance_inside(choice.best.centre_px, frame_size);
  return walk.left_frame && edge < choice.best.radius_px ? LandingStatus::splash_left_frame
                                                         : LandingStatus::no_splash;
}

// Where the predicted path leaves the frame, from along_a on.
cv::Point2d path_exit(const detail::JetPath& path, double along_a, cv::Size frame_size) {
  const double limit_a = along_a + std::hypot(frame_size.width, frame_size.height);
  cv::Point2d last = path.at(along_a);
  for (double a = along_a + 1.0; a < limit_a; a += 1.0) {
    const cv::Point2d next = path.at(a);
    if (detail::distance_inside(next, frame_size) < 0.0) break;
    last = next;
  }
  return last;
}

// Beyond a jet traced to points[coherent_end] (detection.points) and its
// predicted path: the walk through the droplets, the splash candidates and
// their checks, and the report (eq 14's landing point where one passed).
void land_along_path(const cv::Mat& frame, const cv::Mat& grey, const detail::JetPath& path,
                     std::size_t coherent_end, const detail::CoherentJet& jet, int band_half_width,
                     const LandingDetectorParams& params, detail::LandingWorkspace& workspace,
                     JetDetection& detection) {
  const detail::FrameScales& scales = workspace.scales;
  std::vector<cv::Point2d>& points = detection.points;
  // The walk through the droplets to the water's end. It starts back inside
  // the coherent jet: the end test may have fired only past the splash.
  const detail::WalkSettings walk_settings =
      walk_settings_for(params, scales, jet, band_half_width);
  const double coherent_end_a = path.along_of(points[coherent_end]);
  const double start_a =
      std::max(0.5 * coherent_end_a, coherent_end_a - 2.5 * scales.max_splash_radius_px);
  detail::WalkResult walk;
  detail::walk_path(frame, grey, path, start_a, walk_settings, workspace.walk, walk);

  // The splash: the first candidate along the walk that passes its checks.
  const detail::SplashSettings splash_settings = splash_settings_for(params, scales, jet);
  detail::list_splash_candidates(walk, workspace.walk, splash_settings,
                                 detail::kMaxSplashCandidates, workspace.splash);
  const detail::SplashCheckContext context{walk, workspace.walk, walk_settings, splash_settings,
                                           jet,  params,         frame.size()};
  detail::SplashChoice choice;
  detail::choose_splash(frame, grey, path, context, workspace.splash, choice);

  // The report: the coherent trace, then (with a splash) the path every
  // 4 px to it, and eq 14's landing point.
  points.resize(coherent_end + 1);
  if (choice.confidence < 0.0) {
    detection.landing_px = path.at(walk.last_water_a);
    detection.splash_centre_px = detection.landing_px;
    detection.status =
        walk.left_frame ? LandingStatus::splash_left_frame : LandingStatus::trace_lost;
    detection.landing_out_of_view = walk.left_frame;
    if (walk.left_frame) detection.exit_px = path_exit(path, walk.last_water_a, frame.size());
    return;
  }
  const detail::SplashFinding& best = choice.best;
  detection.splash_centre_px = best.centre_px;
  detection.splash_radius_px = best.radius_px;
  detection.landing_px = landing_point(best, path, jet.width_px);
  for (double a = coherent_end_a + 4.0; a < best.along_a; a += 4.0) points.push_back(path.at(a));
  detection.confidence = choice.confidence;
  detection.found = detection.confidence >= params.min_confidence;
  detection.status =
      detection.found ? LandingStatus::landed : status_without_landing(choice, walk, frame.size());
  if (detection.status == LandingStatus::splash_left_frame) {
    detection.landing_out_of_view = true;
    detection.exit_px = path_exit(path, best.along_a, frame.size());
  }
}

// The arcs about the nozzle on which a far jet's water is looked for, and
// how far the trace started there may turn from the way out.
constexpr std::array<double, 4> kSeedArcRowShares{0.15, 0.3, 0.45, 0.6};
constexpr double kSeedMaxStartTurnDeg = 30.0;
// The trace from a seed follows a crest this share of the direction trace's.
constexpr double kSeedTraceRidgeShare = 0.8;
// The trace from a seed turns by at most this a step. A jet seen from
// behind its nozzle and landing far off is nearly straight in the image
// (its bow over hundreds of pixels is tens of pixels: a turn of well under
// 0.1 deg a pixel); where it breaks into droplets, the chord between
// scattered crests swung the trace 30 to 45 deg onto the ground beside it.
constexpr double kSeedMaxTurnDegPerStep = 0.25;
// A trace from a seed, held to its line, can run on past the splash over
// ground whose texture keeps a crest over its threshold (the running
// median it is measured against falls with it): the jet it followed ends
// at its last crest at least this share of the trace's median crest. Its
// path is fitted to that part and the walk to the splash starts from it.
constexpr double kSeedJetCrestShare = 0.5;

detail::RidgeSeedSettings seed_settings_for(const detail::FrameScales& scales,
                                            const detail::RidgeSettings& ridge) {
  detail::RidgeSeedSettings settings;
  for (std::size_t k = 0; k < kSeedArcRowShares.size(); ++k) {
    settings.arc_radii_px[k] = kSeedArcRowShares[k] * scales.frame_size.height;
  }
  settings.side_offset_px = ridge.side_offset_px;
  settings.min_ridge_grey = ridge.min_ridge_grey;
  return settings;
}

// Beyond the direction trace, where the region search found no jet (a jet
// against the sky, or against ground as bright as its region threshold):
// its points are the jet followed, its width and contrast measured along
// them, its path fitted, and the walk and the splash checks are the region
// route's. Where no splash passes them the trace's own report stands.
void land_beyond_ridge(const cv::Mat& frame, const cv::Mat& grey,
                       const LandingDetectorParams& params, detail::LandingWorkspace& workspace,
                       JetDetection& detection, double max_jet_width_px = 1e9,
                       bool end_at_jet_crest = false) {
  const detail::RidgeTrace& trace = workspace.ridge;
  if (trace.left_frame || trace.points.size() < 2) return;
  // The jet followed, into detection.points: the whole trace, or up to its
  // last crest at least kSeedJetCrestShare of the trace's median.
  std::size_t count = trace.points.size();
  if (end_at_jet_crest && !trace.heights.empty()) {
    std::size_t last = 0;  // heights[k] is the crest's at points[k + 1]
    for (std::size_t k = 0; k < trace.heights.size(); ++k) {
      if (trace.heights[k] >= kSeedJetCrestShare * trace.median_ridge_grey) last = k;
    }
    count = std::min(count, last + 2);
  }
  detection.points.assign(trace.points.begin(),
                          trace.points.begin() + static_cast<std::ptrdiff_t>(count));
  const std::vector<cv::Point2d>& points = detection.points;
  if (points.size() < 2) return;
  const cv::Point2d chord = points.back() - points.front();
  const double chord_px = cv::norm(chord);
  if (!(chord_px > 0.0)) return;
  detail::JetPath path;
  if (!detail::fit_jet_path(points, points.size(), chord / chord_px, path)) return;
  const int band_half_width = workspace.scales.band_half_width;
  detail::CoherentJet jet;
  if (!detail::measure_ridge_jet(grey, points, path, band_half_width, params.water_contrast_grey,
                                 workspace.ridge_jet, jet) ||
      jet.width_px > max_jet_width_px) {
    return;
  }
  const bool by_rows = std::abs(chord.y) >= std::abs(chord.x);
  double a0 = 0.0;
  double a1 = 0.0;
  if (!detail::fit_trace_line(points, points.size(), by_rows, a0, a1)) return;
  land_along_path(frame, grey, path, points.size() - 1, jet, band_half_width, params, workspace,
                  detection);
  if (detection.found) {
    detection.jet_found = true;
    detection.scanned_by_rows = by_rows;
    detection.a0 = a0;
    detection.a1 = a1;
    return;
  }
  report_ridge(trace, detection);
}

// Where neither the region search nor the direction trace from the nozzle
// found the jet: a far jet whose water shows only well away from the
// nozzle (landing_ridge_seeds.hpp). From each seed in turn, the trace runs
// on away from the nozzle, and beyond it the walk and the splash checks.
// Only a landing found stands: a ridge away from the nozzle that ends in no
// splash is no evidence of a jet (a track in the ground, a pole).
void land_from_far_seeds(const cv::Mat& frame, const cv::Mat& grey, const cv::Point2d& nozzle_px,
                         const LandingDetectorParams& params, detail::LandingWorkspace& workspace,
                         JetDetection& detection) {
  const detail::FrameScales& scales = workspace.scales;
  detail::RidgeSettings settings = ridge_settings_for(scales, params);
  settings.max_first_gap_px = 0.0;
  settings.max_start_turn_deg = kSeedMaxStartTurnDeg;
  settings.start_cross_reach_px = std::max(1.0, scales.rows_scale);
  settings.start_probe_step_px = 2.0;
  settings.max_turn_deg_per_step = kSeedMaxTurnDegPerStep;
  // The seed stood out across its arc; along the jet from it, a crest a
  // little fainter is followed (a far jet is a few grey levels over ground
  // it only partly covers).
  const detail::RidgeSeedSettings seed_settings = seed_settings_for(scales, settings);
  settings.min_ridge_grey *= kSeedTraceRidgeShare;
  detail::find_ridge_seeds(grey, nozzle_px, seed_settings, workspace.seed_buffers,
                           workspace.ridge_seeds);
  // A jet whose water shows only far off is far: thin. Its trace's chord
  // runs away from the nozzle as its start did.
  const double max_jet_width_px = 0.5 * settings.side_offset_px;
  const double min_cosine = std::cos(kSeedMaxStartTurnDeg * std::numbers::pi / 180.0);
  for (const detail::RidgeSeed& seed : workspace.ridge_seeds) {
    settings.expected_direction = seed.outward;
    detail::trace_ridge(grey, seed.point_px, settings, workspace.ridge);
    if (!workspace.ridge.found) continue;
    const cv::Point2d chord = workspace.ridge.end_px - seed.point_px;
    if (chord.dot(seed.outward) < min_cosine * cv::norm(chord)) continue;
    land_beyond_ridge(frame, grey, params, workspace, detection, max_jet_width_px, true);
    if (detection.found) return;
    clear_detection(detection);
  }
}

}  // namespace

LandingPointDetector::LandingPointDetector(const LandingDetectorParams& params, cv::Size frame_size)
    : params_(params), workspace_(std::make_unique<detail::LandingWorkspace>()) {
  params_.reduction = std::clamp(params_.reduction, 1, 4);
  params_.along_average_px = std::max(1, params_.along_average_px | 1);
  params_.end_test_step = std::max(1, params_.end_test_step);
  params_.end_confirm_steps = std::max(1, params_.end_confirm_steps);
  // Below 0.5 a splash that fails a check would be reported.
  params_.min_confidence = std::clamp(params_.min_confidence, 0.5, 1.0);
  params_.max_splash_radius_px_at_720p = std::max(1.0, params_.max_splash_radius_px_at_720p);
  if (!frame_size.empty()) workspace_->prepare(params_, frame_size);
}

LandingPointDetector::LandingPointDetector(const LandingPointDetector& other)
    : LandingPointDetector(other.params_, other.workspace_->scales.frame_size) {}

LandingPointDetector& LandingPointDetector::operator=(const LandingPointDetector& other) {
  if (this != &other) {
    params_ = other.params_;
    workspace_ = std::make_unique<detail::LandingWorkspace>();
    const cv::Size frame_size = other.workspace_->scales.frame_size;
    if (!frame_size.empty()) workspace_->prepare(params_, frame_size);
  }
  return *this;
}

LandingPointDetector::~LandingPointDetector() = default;

void LandingPointDetector::detect(const cv::Mat& frame, const cv::Point2d& nozzle_px,
                                  JetDetection& detection) {
  clear_detection(detection);
  if (!is_supported_frame(frame)) {
    detection.verdict = FrameVerdict::invalid;
    return;
  }
  detail::LandingWorkspace& workspace = *workspace_;
  workspace.prepare(params_, frame.size());
  const detail::FrameScales& scales = workspace.scales;

  // Eq 10 over the whole frame, and the frame's judgement.
  const GreyFrames frames =
      make_grey_frames(frame, params_.reduction, workspace.grey, workspace.reduced);
  const cv::Mat& grey = *frames.full;
  compute_grey_statistics(workspace.reduced, workspace.statistics);
  detection.verdict = judge_frame(workspace.statistics, params_.quality);
  if (detection.verdict != FrameVerdict::usable) return;

  detect_by_region(frame, grey, nozzle_px, frames.scale, false, detection);
  if (detection.status != LandingStatus::no_jet) {
    detection.jet_found = true;
  } else if (params_.direction_trace_min_ridge_grey > 0.0) {
    const detail::RidgeSettings settings = ridge_settings_for(scales, params_);
    trace_along_direction(grey, nozzle_px, settings, workspace.ridge, detection);
    if (detection.jet_found) {
      land_beyond_ridge(frame, grey, params_, workspace, detection);
    } else {
      land_from_far_seeds(frame, grey, nozzle_px, params_, workspace, detection);
    }
  }
  if (detection.jet_found && !detection.found &&
      !is_jet_entering_view(detection, nozzle_px, scales,
                            params_.min_length_fraction * scales.diagonal_px)) {
    clear_detection(detection);
  }
  // A near jet: its water and splash one short blob at the nozzle, shorter
  // or less elongated than a jet's region must be. Its splash is the
  // evidence: only a landing found stands.
  if (!detection.jet_found) {
    detect_by_region(frame, grey, nozzle_px, frames.scale, true, detection);
    if (detection.found) {
      detection.jet_found = true;
    } else {
      clear_detection(detection);
    }
  }
}

void LandingPointDetector::detect_by_region(const cv::Mat& frame, const cv::Mat& grey,
                                            const cv::Point2d& nozzle_px, double reduced_scale,
                                            bool short_jet, JetDetection& detection) {
  detail::LandingWorkspace& workspace = *workspace_;
  const detail::FrameScales& scales = workspace.scales;

  // The jet's region among the bright ones (Fig 8).
  // The regions are labelled once a frame: the short jet's search looks
  // again at the same ones.
  if (!short_jet) {
    detail::label_bright_regions(workspace.reduced, workspace.statistics, params_,
                                 workspace.regions);
  }
  const detail::JetRegionKind kind =
      short_jet ? detail::JetRegionKind::short_jet : detail::JetRegionKind::long_jet;
  cv::Point2d centroid_px;
  if (!detail::find_jet_region(workspace.regions, nozzle_px, reduced_scale, scales.diagonal_px,
                               params_, kind, centroid_px)) {
    return;
  }

  // The trace of the coherent jet (Fig 9, eq 10 to 12).
  const detail::TracePlan plan = detail::plan_trace(
      nozzle_px, centroid_px, frame.size(), scales.half_window, scales.band_half_width, params_);
  detection.scanned_by_rows = plan.by_rows;
  std::vector<cv::Point2d>& points = detection.points;
  points.reserve(scales.points_capacity);
  const std::size_t coherent_end =
      detail::trace_coherent_jet(frame, grey, plan, params_, workspace.trace, points);

  // Eq 13's line, and the coherent jet's width and contrast.
  if (!detail::fit_trace_line(points, coherent_end + 1, plan.by_rows, detection.a0, detection.a1)) {
    return;
  }
  const detail::CoherentJet jet = detail::measure_coherent_jet(
      workspace.trace, coherent_end + 1, detection.a1, short_jet ? kShortJetWidthQuantile : 0.5);

  // The path beyond: a parabola about eq 13's line through the coherent jet.
  detail::JetPath path;
  if (!detail::fit_jet_path(points, coherent_end + 1, detail::line_direction(plan, detection.a1),
                            path)) {
    return;
  }

  land_along_path(frame, grey, path, coherent_end, jet, plan.band_half_width, params_, workspace,
                  detection);
  // Without a landing, what the region's trace followed is a jet only if it
  // looks like water: clear of its ground as the water test asks, and not
  // fire-coloured over most of its length (a flame's bright core starts a
  // region at the nozzle as readily as a jet does). Else the trace along
  // the jet's own direction looks again.
  if (!detection.found &&
      (jet.contrast_grey < params_.water_contrast_grey ||
       detail::fire_coloured_share(workspace.trace.colours, coherent_end + 1,
                                   params_.max_red_over_blue) > kMaxFireColouredShare)) {
    clear_detection(detection);
  }
}

}  // namespace firetrack::vision
