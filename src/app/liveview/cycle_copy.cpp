#include "cycle_copy.hpp"

#include <cstring>

namespace firetrack::app::liveview {

void copy_status(const control::Controller& controller, const DaemonStatus& daemon,
                 CycleCopy& copy) {
  copy.status = controller.status();
  copy.command = controller.command();
  copy.daemon = daemon;
  const std::vector<control::KnownFire>& fires = controller.fires();
  copy.fires.resize(fires.size());
  for (std::size_t i = 0; i < fires.size(); ++i) {
    copy.fires[i] = {fires[i].ground_m,     fires[i].inside_radius,
                     fires[i].reachable,    fires[i].water_at.has_value(),
                     fires[i].out_of_reach, fires[i].out};
  }
}

void copy_frame(const control::Controller& controller, CycleCopy& copy) {
  const hal::Frame* frame = controller.last_frame();
  copy.flames.clear();
  copy.jet_points.clear();
  copy.jet_found = false;
  copy.splash_radius_px = 0.0;
  copy.predicted_nozzle_px.reset();
  copy.has_frame = frame && frame->data && frame->width_px > 0 && frame->height_px > 0;
  if (!copy.has_frame) return;

  const bool infrared = frame->format == hal::PixelFormat::grey8;
  const int channels = infrared ? 1 : 3;
  // create() keeps the buffer when the size and type are unchanged.
  copy.pixels.create(frame->height_px, frame->width_px, infrared ? CV_8UC1 : CV_8UC3);
  const std::size_t row_bytes = static_cast<std::size_t>(frame->width_px) * channels;
  for (int row = 0; row < frame->height_px; ++row) {
    std::memcpy(copy.pixels.ptr(row),
                frame->data + static_cast<std::ptrdiff_t>(row) * frame->stride_bytes, row_bytes);
  }
  copy.frame_sequence = frame->sequence;
  copy.frame_filter = frame->filter;

  if (infrared) {
    for (const vision::FlameCandidate& flame : controller.last_flames().candidates) {
      copy.flames.push_back({flame.bbox_px, flame.bottom_px});
    }
    return;
  }
  const vision::JetDetection& jet = controller.last_jet();
  copy.jet_found = jet.found;
  copy.jet_points.assign(jet.points.begin(), jet.points.end());
  copy.landing_px = jet.landing_px;
  copy.splash_centre_px = jet.splash_centre_px;
  copy.splash_radius_px = jet.splash_radius_px;
  if (const auto& nozzle = controller.predicted_nozzle_px()) {
    copy.predicted_nozzle_px = cv::Point2d(nozzle->x(), nozzle->y());
  }
}

void copy_timeline(const control::Controller& controller,
                   std::vector<control::TransitionRecord>& timeline) {
  const control::TransitionLog& all = controller.transitions();
  std::size_t first = all.first();
  for (std::size_t i = all.size(); i-- > all.first();) {
    if (all[i].reason == control::TransitionReason::alarm_raised) {
      first = i;
      break;
    }
  }
  if (all.size() - first > kMaxTimelineEntries) first = all.size() - kMaxTimelineEntries;
  timeline.assign(all.begin() + static_cast<std::ptrdiff_t>(first - all.first()), all.end());
}

}  // namespace firetrack::app::liveview
