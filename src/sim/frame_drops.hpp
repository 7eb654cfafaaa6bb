#pragma once
// Which frames the simulated camera exposes but never delivers: losses in
// runs, as a USB camera's or a driver's queue overruns for a while, by a
// two-state (Gilbert) chain over the frames. Its share of lost frames is
// the scenario's drop_probability and its runs last drop_burst_frames on
// average (geometrically distributed). Seeded: the same seed loses the
// same frames.

#include <cstdint>
#include <random>

namespace firetrack::sim {

class FrameDrops {
 public:
  FrameDrops(double drop_probability, double mean_burst_frames, std::uint64_t seed);

  // Whether the next frame, in exposure order, is lost. Called once for
  // every frame the sensor exposes.
  bool next_lost();

 private:
  double start_probability_ = 0.0;  // a kept frame is followed by a lost one
  double end_probability_ = 1.0;    // a lost frame is followed by a kept one
  bool losing_ = false;
  std::mt19937_64 random_;
};

}  // namespace firetrack::sim
