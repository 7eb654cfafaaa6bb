#pragma once
// The live view's own thread: takes each cycle copy from the mailbox,
// draws the overlays, encodes the JPEG and publishes it with the status,
// so that none of that work is on the control thread.

#include <functional>
#include <opencv2/core/mat.hpp>
#include <thread>
#include <vector>

#include "counters.hpp"
#include "cycle_mailbox.hpp"
#include "latest_view.hpp"
#include "status_json.hpp"

namespace firetrack::app::liveview {

class FrameEncoder {
 public:
  // `before_encode` (tests) runs on the encoder's thread with the slot
  // held, before each copy is drawn: a test holds the encoder busy there.
  FrameEncoder(CycleMailbox& mailbox, LatestView& latest, LiveViewCounters& counters, SiteView site,
               int jpeg_quality, std::function<void()> before_encode = {});
  ~FrameEncoder();  // stops
  FrameEncoder(const FrameEncoder&) = delete;
  FrameEncoder& operator=(const FrameEncoder&) = delete;

  void stop();

 private:
  void run();
  void encode(const CycleCopy& copy);

  CycleMailbox& mailbox_;
  LatestView& latest_;
  LiveViewCounters& counters_;
  StatusDocument status_;
  std::vector<int> jpeg_parameters_;
  std::function<void()> before_encode_;
  cv::Mat canvas_;
  std::vector<unsigned char> jpeg_;
  std::thread thread_;
};

}  // namespace firetrack::app::liveview
