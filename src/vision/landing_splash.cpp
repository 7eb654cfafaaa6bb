#include "landing_splash.hpp"

#include <algorithm>
#include <cmath>

namespace firetrack::vision::detail {

namespace {

// The radius search reaches this many times the largest splash's radius.
constexpr double kRadiusSearchFactor = 1.5;
// The radius is where the water's mean contrast over a ring falls below this
// share of the centre's.
constexpr double kRadiusFadeShare = 0.1;
// The centre is rings 0 to 3, however small the search's reach (a small
// frame, or a small max_splash_radius_px_at_720p).
constexpr std::size_t kCentreRings = 4;
// The centroid is taken over this many times the faded radius: the spray's
// last droplets lie beyond where the mist fades.
constexpr double kCentroidRadiusFactor = 1.25;
// The arriving stream's corridor, either side, as a share of the centroid's
// radius.
constexpr double kStreamCorridorFactor = 0.3;
// The stream's share of the disc is capped: past it the splash is not much
// more than the stream, and the correction would run away.
constexpr double kMaxStreamCorrection = 0.7;

bool inside(const cv::Mat& image, const cv::Point& p) {
  return p.x >= 0 && p.y >= 0 && p.x < image.cols && p.y < image.rows;
}

bool fire_coloured(const cv::Mat& frame, const cv::Point& p, double max_red_over_blue) {
  if (frame.channels() != 3) return false;
  const cv::Vec3b& pixel = frame.at<cv::Vec3b>(p);
  return pixel[2] - pixel[0] > max_red_over_blue;
}

cv::Point rounded(const cv::Point2d& p) { return {cvRound(p.x), cvRound(p.y)}; }

double median_of(std::vector<double>& values) {
  if (values.empty()) return 0.0;
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

// The contrast map's mark of fire-coloured pixels.
constexpr float kFire = -1.0F;

// The contrast map over its box (SplashBuffers::map).
struct MapView {
  const std::vector<float>& map;
  const cv::Rect& box;
  float at(int x, int y) const {
    return map[static_cast<std::size_t>((y - box.y) * box.width + (x - box.x))];
  }
};

cv::Rect box_about(cv::Point2d centre, double reach_px, const cv::Rect& within) {
  const int reach = static_cast<int>(std::ceil(reach_px)) + 1;
  return cv::Rect(static_cast<int>(centre.x) - reach, static_cast<int>(centre.y) - reach,
                  2 * reach + 2, 2 * reach + 2) &
         within;
}

// The contrast over the ground's median (plus map_floor_grey) about
// `centre`: 0 at or below it, kFire where fire-coloured.
void contrast_map(const cv::Mat& frame, const cv::Mat& grey, cv::Point2d centre, double reach_px,
                  const SplashSettings& settings, SplashBuffers& buffers) {
  buffers.box = box_about(centre, reach_px, cv::Rect(0, 0, grey.cols, grey.rows));
  const cv::Rect& box = buffers.box;
  buffers.samples.clear();
  for (int y = box.y; y < box.br().y; y += 3) {
    const std::uint8_t* row = grey.ptr<std::uint8_t>(y);
    for (int x = box.x; x < box.br().x; x += 3) buffers.samples.push_back(row[x]);
  }
  buffers.map.resize(static_cast<std::size_t>(box.area()));
  if (buffers.samples.empty()) return;
  const auto middle =
      buffers.samples.begin() + static_cast<std::ptrdiff_t>(buffers.samples.size() / 2);
  std::nth_element(buffers.samples.begin(), middle, buffers.samples.end());
  const int floor = *middle + static_cast<int>(std::lround(settings.map_floor_grey));
  const bool colour = frame.channels() == 3;
  const auto max_red_over_blue = static_cast<int>(std::floor(settings.max_red_over_blue));
  for (int y = box.y; y < box.br().y; ++y) {
    const std::uint8_t* row = grey.ptr<std::uint8_t>(y);
    const std::uint8_t* bgr = colour ? frame.ptr<std::uint8_t>(y) : nullptr;
    float* out = buffers.map.data() + static_cast<std::ptrdiff_t>((y - box.y) * box.width);
    for (int x = box.x; x < box.br().x; ++x, ++out) {
      const int contrast = row[x] - floor;
      *out = 0.0F;
      if (contrast <= 0) continue;
      // Fire hides what is behind it: marked, and left out of every mean.
      *out = colour && bgr[3 * x + 2] - bgr[3 * x] > max_red_over_blue
                 ? kFire
                 : static_cast<float>(contrast);
    }
  }
}

// The contrast-weighted centroid within radius of centre, iterated.
cv::Point2d plain_centroid(const MapView& view, cv::Point2d centre, double radius) {
  for (int iteration = 0; iteration < 4; ++iteration) {
    const cv::Rect box = box_about(centre, radius, view.box);
    double mass = 0.0;
    cv::Point2d moment(0.0, 0.0);
    for (int y = box.y; y < box.br().y; ++y) {
      for (int x = box.x; x < box.br().x; ++x) {
        const float value = view.at(x, y);
        if (value <= 0.0F) continue;
        const cv::Point2d q = cv::Point2d(x, y) - centre;
        if (q.x * q.x + q.y * q.y > radius * radius) continue;
        mass += value;
        moment += value * q;
      }
    }
    if (mass <= 0.0) break;
    centre += moment * (1.0 / mass);
  }
  return centre;
}

// Where the water's mean contrast over rings about `centre` fades below
// kRadiusFadeShare of the centre's (rings 0 to 3). Only the far half of
// each ring counts: the arriving stream never reaches it. 0 without water
// at the centre.
double faded_radius(const MapView& view, cv::Point2d centre, cv::Point2d direction,
                    const SplashSettings& settings, SplashBuffers& buffers, bool& at_limit) {
  const int reach = static_cast<int>(std::ceil(kRadiusSearchFactor * settings.max_radius_px));
  const std::size_t rings = splash_ring_count(settings.max_radius_px);
  buffers.ring_sum.assign(rings, 0.0);
  buffers.ring_count.assign(rings, 0.0);
  const cv::Rect box = box_about(centre, reach, view.box);
  for (int y = box.y; y < box.br().y; ++y) {
    for (int x = box.x; x < box.br().x; ++x) {
      const cv::Point2d q = cv::Point2d(x, y) - centre;
      const double squared = q.x * q.x + q.y * q.y;
      if (squared >= 16.0 && q.dot(direction) < 0.0) continue;
      const double radius = std::sqrt(squared);
      if (radius > reach) continue;
      const float value = view.at(x, y);
      if (value == kFire) continue;
      const auto ring = static_cast<std::size_t>(radius);
      buffers.ring_sum[ring] += value;
      buffers.ring_count[ring] += 1.0;
    }
  }
  at_limit = false;
  double centre_sum = 0.0;
  double centre_count = 0.0;
  for (std::size_t ring = 0; ring < kCentreRings; ++ring) {
    centre_sum += buffers.ring_sum[ring];
    centre_count += buffers.ring_count[ring];
  }
  if (centre_count <= 0.0 || centre_sum <= 0.0) return 0.0;
  const double fade = kRadiusFadeShare * centre_sum / centre_count;
  for (std::size_t ring = kCentreRings; ring < buffers.ring_sum.size(); ++ring) {
    if (buffers.ring_count[ring] <= 0.0) continue;
    if (buffers.ring_sum[ring] / buffers.ring_count[ring] < fade) return static_cast<double>(ring);
  }
  at_limit = true;
  return reach;
}

// The water's centroid within `radius` of the centre, with the arriving
// stream removed. The splash is symmetric about its centre, the stream is
// not: it arrives from the nozzle's side and would pull a plain centroid
// back. Its mass per pixel along is measured in its corridor just before
// the disc (from 2 to 1 radius back) and taken to go on to the centre, so
// that the disc holds one radius of it, on average half a radius back; that
// is removed from the centroid along the path. Across, the plain centroid.
cv::Point2d stream_free_centroid(const MapView& view, const JetPath& path, cv::Point2d centre,
                                 double radius, double& stream_share, double& last_shift) {
  const int corridor = static_cast<int>(std::ceil(kStreamCorridorFactor * radius)) - 1;
  last_shift = 0.0;
  stream_share = 0.0;
  for (int iteration = 0; iteration < 8; ++iteration) {
    const cv::Point2d direction = path.tangent(path.along_of(centre));
    const cv::Point2d normal(-direction.y, direction.x);
    const cv::Rect box = box_about(centre, radius, view.box);
    double mass = 0.0, along_moment = 0.0, cross_moment = 0.0;
    for (int y = box.y; y < box.br().y; ++y) {
      for (int x = box.x; x < box.br().x; ++x) {
        const float value = view.at(x, y);
        if (value <= 0.0F) continue;
        const cv::Point2d q = cv::Point2d(x, y) - centre;
        if (q.x * q.x + q.y * q.y > radius * radius) continue;
        mass += value;
        along_moment += value * q.dot(direction);
        cross_moment += value * q.dot(normal);
      }
    }
    if (mass <= 0.0) break;
    // Per pixel along, over the steps of the corridor in view: a near
    // jet's disc lies within two radii of the frame's edge, its corridor
    // partly beyond it, where no water is seen but the stream still ran.
    double stream = 0.0;
    double steps = 0.0;
    double steps_in_view = 0.0;
    for (double a = -2.0 * radius; a < -radius; a += 1.0) {
      steps += 1.0;
      if (!view.box.contains(rounded(centre + a * direction))) continue;
      steps_in_view += 1.0;
      for (int t = -corridor; t <= corridor; ++t) {
        const cv::Point pixel = rounded(centre + a * direction + static_cast<double>(t) * normal);
        if (view.box.contains(pixel)) stream += std::max(0.0F, view.at(pixel.x, pixel.y));
      }
    }
    if (steps_in_view > 0.0) stream *= steps / steps_in_view;
    const double stream_mass = std::min(stream, kMaxStreamCorrection * mass);
    stream_share = stream_mass / mass;
    const double along = (along_moment + 0.5 * stream_mass * radius) / (mass - stream_mass);
    const cv::Point2d move = along * direction + (cross_moment / mass) * normal;
    centre += move;
    last_shift = std::hypot(move.x, move.y);
    if (last_shift < 0.05) break;
  }
  return centre;
}

}  // namespace

std::size_t splash_ring_count(double max_radius_px) {
  const int reach = static_cast<int>(std::ceil(kRadiusSearchFactor * max_radius_px));
  return std::max(static_cast<std::size_t>(reach) + 1, kCentreRings);
}

void walk_path(const cv::Mat& frame, const cv::Mat& grey, const JetPath& path, double start_a,
               const WalkSettings& settings, WalkBuffers& buffers, WalkResult& result) {
  buffers.offset.clear();
  buffers.width.clear();
  buffers.droplet.clear();
  result = WalkResult{};
  result.start_a = start_a;
  result.last_water_a = start_a;
  double ground = 0.0;
  double droplet_contrast = settings.droplet_contrast_grey;
  const int steps = static_cast<int>(settings.max_walk_px);
  for (int step = 0; step <= steps; ++step) {
    const double a = start_a + step;
    const cv::Point2d centre = path.at(a);
    if (!inside(grey, rounded(centre))) {
      result.left_frame = true;
      break;
    }
    const cv::Point2d across = path.across(a);
    if (step % 4 == 0) {
      // The local ground, every 4 steps: the median across a band wider
      // than any splash, and its texture (robust sigma), which a droplet
      // must stand clear of.
      buffers.band.clear();
      for (int t = -settings.band_half_width_px; t <= settings.band_half_width_px; t += 2) {
        const cv::Point p = rounded(centre + t * across);
        if (inside(grey, p)) buffers.band.push_back(grey.at<std::uint8_t>(p));
      }
      ground = median_of(buffers.band);
      for (double& value : buffers.band) value = std::abs(value - ground);
      const double sigma = 1.4826 * median_of(buffers.band);
      droplet_contrast =
          std::max(settings.droplet_contrast_grey, settings.droplet_ground_sigmas * sigma);
    }
    const double half =
        std::min(settings.corridor_max_px, settings.jet_width_px + settings.corridor_growth * step);
    const int half_px = static_cast<int>(std::ceil(half));
    double mass = 0.0;
    double moment = 0.0;
    double width = 0.0;
    bool droplet = false;
    for (int t = -half_px; t <= half_px; ++t) {
      const cv::Point p = rounded(centre + t * across);
      if (!inside(grey, p)) continue;
      const double contrast = grey.at<std::uint8_t>(p) - ground;
      if (contrast < settings.water_contrast_grey) continue;
      if (fire_coloured(frame, p, settings.max_red_over_blue)) continue;
      mass += contrast;
      moment += contrast * t;
      width += 1.0;
      if (contrast >= droplet_contrast) droplet = true;
    }
    buffers.width.push_back(width);
    buffers.droplet.push_back(droplet ? 1 : 0);
    buffers.offset.push_back(mass > 0.0 ? moment / mass : 0.0);
    if (droplet || width >= 2.0 * settings.jet_width_px) {
      result.last_water_a = a;
    } else if (a - result.last_water_a > settings.max_gap_px) {
      break;
    }
  }
}

void list_splash_candidates(const WalkResult& walk, const WalkBuffers& walk_buffers,
                            const SplashSettings& settings, std::size_t max_candidates,
                            SplashBuffers& buffers) {
  std::vector<SplashCandidate>& candidates = buffers.candidates;
  std::vector<double>& smoothed = buffers.smoothed;
  candidates.clear();
  const std::size_t steps = walk_buffers.width.size();
  if (steps == 0) return;
  // The water's width, averaged over a window of half the smallest
  // splash's radius either side.
  const auto half = static_cast<std::size_t>(std::max(2.0, 0.5 * settings.min_radius_px));
  smoothed.resize(steps);
  double sum = 0.0;
  std::size_t low = 0;
  std::size_t high = 0;  // one past the window's last step
  for (std::size_t step = 0; step < steps; ++step) {
    while (high < steps && high <= step + half) sum += walk_buffers.width[high++];
    while (low + half < step) sum -= walk_buffers.width[low++];
    smoothed[step] = sum / static_cast<double>(high - low);
  }
  // Runs of wide steps (dips shorter than the window bridged), each seeded
  // at its widest step: a splash's widest chords pass near its centre.
  const double threshold = settings.min_candidate_width_px;
  std::size_t step = 0;
  while (step < steps && candidates.size() < max_candidates) {
    if (smoothed[step] < threshold) {
      ++step;
      continue;
    }
    std::size_t widest = step;
    std::size_t end = step;
    while (end < steps) {
      std::size_t next = end + 1;
      while (next < steps && smoothed[next] < threshold && next - end <= half) ++next;
      if (next >= steps || smoothed[next] < threshold) break;
      end = next;
      if (smoothed[end] > smoothed[widest]) widest = end;
    }
    SplashCandidate candidate;
    candidate.along_a = walk.start_a + static_cast<double>(widest);
    candidate.offset_px = walk_buffers.offset[widest];
    candidate.first_a = walk.start_a + static_cast<double>(step);
    candidate.last_a = walk.start_a + static_cast<double>(end);
    candidates.push_back(candidate);
    step = end + 1;
  }
  // The widest water near where the water ends, if in no run.
  const auto first = static_cast<std::size_t>(
      std::max(0.0, walk.last_water_a - walk.start_a - 2.5 * settings.max_radius_px));
  if (first >= steps) return;
  std::size_t widest = first;
  for (std::size_t other = first; other < steps; ++other) {
    if (smoothed[other] >= smoothed[widest]) widest = other;
  }
  if (smoothed[widest] <= 0.0) return;
  const double widest_a = walk.start_a + static_cast<double>(widest);
  for (const SplashCandidate& candidate : candidates) {
    if (widest_a >= candidate.first_a && widest_a <= candidate.last_a) return;
  }
  if (candidates.size() >= max_candidates) candidates.pop_back();
  SplashCandidate candidate;
  candidate.along_a = widest_a;
  candidate.offset_px = walk_buffers.offset[widest];
  candidate.first_a = widest_a - settings.min_radius_px;
  candidate.last_a = widest_a + settings.min_radius_px;
  const auto position =
      std::find_if(candidates.begin(), candidates.end(),
                   [&](const SplashCandidate& other) { return other.along_a > widest_a; });
  candidates.insert(position, candidate);
}

void find_splash(const cv::Mat& frame, const cv::Mat& grey, const JetPath& path,
                 const SplashCandidate& candidate, const SplashSettings& settings,
                 SplashBuffers& buffers, SplashFinding& finding) {
  finding = SplashFinding{};
  cv::Point2d centre =
      path.at(candidate.along_a) + candidate.offset_px * path.across(candidate.along_a);
  // The map reaches far enough for the centre to move by the largest
  // splash's radius and still see its rings.
  contrast_map(frame, grey, centre, 2.0 * settings.max_radius_px, settings, buffers);
  if (buffers.box.width < 3 || buffers.box.height < 3) return;
  const MapView view{buffers.map, buffers.box};

  centre = plain_centroid(view, centre, 0.5 * settings.max_radius_px);
  double radius = 0.0;
  for (int round = 0; round < 2; ++round) {
    const cv::Point2d direction = path.tangent(path.along_of(centre));
    radius = faded_radius(view, centre, direction, settings, buffers, finding.radius_at_limit);
    if (radius <= 0.0) return;
    centre = stream_free_centroid(view, path, centre, kCentroidRadiusFactor * radius,
                                  finding.stream_share, finding.last_shift_px);
  }
  finding.located = true;
  finding.centre_px = centre;
  finding.radius_px = radius;
  finding.along_a = path.along_of(centre);
  finding.path_offset_px = (centre - path.at(finding.along_a)).dot(path.across(finding.along_a));

  // The disc's mean contrast and coverage, clear of the stream's corridor:
  // mist and spray cover a splash, a run of droplets leaves it mostly
  // ground.
  const cv::Point2d direction = path.tangent(finding.along_a);
  const cv::Point2d normal(-direction.y, direction.x);
  const cv::Rect box = box_about(centre, radius, view.box);
  double sum = 0.0;
  double covered = 0.0;
  double count = 0.0;
  for (int y = box.y; y < box.br().y; ++y) {
    for (int x = box.x; x < box.br().x; ++x) {
      const cv::Point2d q = cv::Point2d(x, y) - centre;
      if (q.x * q.x + q.y * q.y > radius * radius) continue;
      if (q.dot(direction) < 0.0 && std::abs(q.dot(normal)) < settings.jet_width_px) continue;
      const float value = view.at(x, y);
      if (value == kFire) continue;
      sum += value;
      covered += value > 0.0F ? 1.0 : 0.0;
      count += 1.0;
    }
  }
  finding.disc_contrast = count > 0.0 ? sum / count : 0.0;
  finding.coverage = count > 0.0 ? covered / count : 0.0;
}

WaterShares water_shares(const WalkResult& walk, const WalkBuffers& walk_buffers, double from_a,
                         double length_px, double wide_px) {
  WaterShares shares;
  if (length_px <= 0.0) return shares;
  const auto steps = static_cast<std::ptrdiff_t>(walk_buffers.width.size());
  const auto first = static_cast<std::ptrdiff_t>(std::ceil(from_a - walk.start_a));
  const auto last = static_cast<std::ptrdiff_t>(std::floor(from_a + length_px - walk.start_a));
  for (std::ptrdiff_t step = std::max<std::ptrdiff_t>(0, first); step <= last && step < steps;
       ++step) {
    const auto index = static_cast<std::size_t>(step);
    const bool wide = walk_buffers.width[index] >= wide_px;
    const bool droplet = walk_buffers.droplet[index] != 0;
    if (droplet || wide) shares.water += 1.0;
    if (droplet && !wide) shares.stream += 1.0;
  }
  if (walk.left_frame) {
    const double outside = from_a + length_px - (walk.start_a + static_cast<double>(steps));
    if (outside > 0.0) shares.water += std::min(outside, length_px);
  }
  shares.water /= length_px;
  shares.stream /= length_px;
  return shares;
}

}  // namespace firetrack::vision::detail
