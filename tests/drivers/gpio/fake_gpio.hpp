#pragma once
// GPIO chips in memory behind the LineProvider seam: the tests drive the
// inputs' levels and edges from "outside", read what the outputs drive, and
// make lines fail, chips vanish and come back, or lines be held by another
// process. Thread-safe: the filter's thread uses its lines while a test
// moves the limit switches.

#include <cstddef>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "firetrack/drivers/gpio/line_provider.hpp"

namespace firetrack::drivers::testing {

class FakeGpio final : public LineProvider {
 public:
  FakeGpio();

  // A chip whose lines have these names (index = offset; "" for unnamed).
  void add_chip(const std::string& chip, std::vector<std::string> line_names);

  // The outside world. An input's change queues its edge where the line
  // was requested with edge events.
  void set_level(const LineAddress& address, bool high);
  // High-and-back (or low-and-back): two edges, the level unchanged.
  void pulse(const LineAddress& address);
  // `count` alternating edges, as a chattering contact; level unchanged.
  void chatter(const LineAddress& address, int count);
  // Every handle on the chip fails from now on, and opening finds no chip;
  // restore_chip brings it back as a new device (old handles stay dead).
  void vanish_chip(const std::string& chip);
  void restore_chip(const std::string& chip);
  void fail_reads(const LineAddress& address, bool failing);
  void fail_writes(const LineAddress& address, bool failing);
  // Another process holds the line.
  void hold(const LineAddress& address, const std::string& consumer);

  // Observations.
  bool level(const LineAddress& address) const;
  bool requested(const LineAddress& address) const;
  bool requested_with_edges(const LineAddress& address) const;
  bool requested_as_output(const LineAddress& address) const;
  LineBias bias(const LineAddress& address) const;
  // Every level driven on the line, the request's initial level first.
  std::vector<bool> driven_levels(const LineAddress& address) const;
  std::size_t pending_edges(const LineAddress& address) const;
  int open_count(const LineAddress& address) const;
  // Every successful write on any line, in order: "gpiochip0 line 'EN'=1".
  std::vector<std::string> journal() const;

  LineResult<std::unique_ptr<InputLine>> open_input(const LineAddress& address,
                                                    LineBias bias) override;
  LineResult<std::unique_ptr<EventLine>> open_edge_input(const LineAddress& address,
                                                         LineBias bias) override;
  LineResult<std::unique_ptr<OutputLine>> open_output(const LineAddress& address,
                                                      bool initial_high) override;

  struct Line {
    std::string name;
    bool level = false;
    bool requested = false;
    std::string holder;
    bool edges = false;
    bool output = false;
    LineBias bias = LineBias::as_is;
    std::deque<LineEdge> pending;
    bool fail_reads = false;
    bool fail_writes = false;
    std::vector<bool> driven;
    int opens = 0;
  };
  struct Chip {
    std::vector<Line> lines;
    bool present = true;
    int generation = 0;
  };
  struct State {
    mutable std::mutex mutex;
    std::map<std::string, Chip> chips;
    std::vector<std::string> journal;
  };

 private:
  // Opens with the mutex held; the offset of the line, or why not.
  LineResult<unsigned int> claim(const LineAddress& address, const std::string& kind);
  Line& find(const LineAddress& address);
  const Line& find(const LineAddress& address) const;

  std::shared_ptr<State> state_;
};

}  // namespace firetrack::drivers::testing
