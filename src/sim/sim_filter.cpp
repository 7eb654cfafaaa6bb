#include <algorithm>

#include "firetrack/sim/sim_devices.hpp"

namespace firetrack::sim {

SimFilter::SimFilter(double travel_s, hal::FilterPosition start)
    : travel_s_(travel_s), target_(start) {
  status_.position = start;
  status_.requested = start;
}

void SimFilter::request(hal::FilterPosition position) {
  if (position == status_.requested && status_.position == position) return;
  status_.requested = position;
  target_ = position;
  request_pending_ = true;
}

void SimFilter::advance(hal::Timestamp now) {
  now_ = now;
  if (request_pending_) {
    request_pending_ = false;
    // A jammed mechanism does not leave its end position.
    if (!jammed_ && status_.position != target_) {
      status_.position = hal::FilterPosition::moving;
      move_started_ = now;
    }
  }
  if (status_.position == hal::FilterPosition::moving && !jammed_ &&
      now - move_started_ >= hal::from_seconds(travel_s_)) {
    status_.position = target_;
    status_.settled_at = now;
  }
}

double SimFilter::progress() const {
  if (status_.position != hal::FilterPosition::moving) return 1.0;
  return std::clamp(hal::seconds(now_ - move_started_) / travel_s_, 0.0, 1.0);
}

}  // namespace firetrack::sim
