#include "fake_gpio.hpp"

#include <stdexcept>

namespace firetrack::drivers::testing {

namespace {

using Line = FakeGpio::Line;
using State = FakeGpio::State;

// One requested line; dead once its chip vanished, even after it returns.
class Handle {
 public:
  Handle(std::shared_ptr<State> state, LineAddress address, unsigned int offset, int generation)
      : state_(std::move(state)),
        address_(std::move(address)),
        offset_(offset),
        generation_(generation) {}

  ~Handle() {
    std::lock_guard lock(state_->mutex);
    if (Line* line = live()) line->requested = false;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;

 protected:
  // The line, where its chip is still the one this handle was opened on.
  Line* live() {
    auto chip = state_->chips.find(address_.chip);
    if (chip == state_->chips.end() || !chip->second.present ||
        chip->second.generation != generation_) {
      return nullptr;
    }
    return &chip->second.lines[offset_];
  }
  std::string gone(const std::string& what) const {
    return describe(address_) + ": " + what + " failed: the device is gone";
  }

  std::shared_ptr<State> state_;
  LineAddress address_;
  unsigned int offset_;
  int generation_;
};

class FakeInput final : public EventLine, private Handle {
 public:
  using Handle::Handle;

  LineResult<bool> read_level() override {
    std::lock_guard lock(state_->mutex);
    Line* line = live();
    if (line == nullptr) return unexpected(gone("read"));
    if (line->fail_reads) return unexpected(describe(address_) + ": read failed: I/O error");
    return line->level;
  }

  LineResult<bool> wait_for_edge(hal::Duration) override {
    std::lock_guard lock(state_->mutex);
    Line* line = live();
    if (line == nullptr) return unexpected(gone("waiting for edges"));
    return !line->pending.empty();
  }

  LineResult<LineEdge> read_edge() override {
    std::lock_guard lock(state_->mutex);
    Line* line = live();
    if (line == nullptr) return unexpected(gone("reading an edge"));
    if (line->pending.empty()) throw std::logic_error("read_edge without a waiting edge");
    const LineEdge edge = line->pending.front();
    line->pending.pop_front();
    return edge;
  }
};

class FakeOutput final : public OutputLine, private Handle {
 public:
  using Handle::Handle;

  std::optional<std::string> write_level(bool high) override {
    std::lock_guard lock(state_->mutex);
    Line* line = live();
    if (line == nullptr) return gone("write");
    if (line->fail_writes) return describe(address_) + ": write failed: I/O error";
    line->level = high;
    line->driven.push_back(high);
    state_->journal.push_back(describe(address_) + (high ? "=1" : "=0"));
    return std::nullopt;
  }
};

}  // namespace

FakeGpio::FakeGpio() : state_(std::make_shared<State>()) {}

void FakeGpio::add_chip(const std::string& chip, std::vector<std::string> line_names) {
  std::lock_guard lock(state_->mutex);
  Chip& added = state_->chips[chip];
  for (std::string& name : line_names) {
    added.lines.push_back(Line{});
    added.lines.back().name = std::move(name);
  }
}

Line& FakeGpio::find(const LineAddress& address) {
  Chip& chip = state_->chips.at(address.chip);
  if (const auto* name = std::get_if<std::string>(&address.line)) {
    for (Line& line : chip.lines) {
      if (line.name == *name) return line;
    }
    throw std::invalid_argument("no fake line " + describe(address));
  }
  return chip.lines.at(std::get<unsigned int>(address.line));
}

const Line& FakeGpio::find(const LineAddress& address) const {
  return const_cast<FakeGpio*>(this)->find(address);
}

void FakeGpio::set_level(const LineAddress& address, bool high) {
  std::lock_guard lock(state_->mutex);
  Line& line = find(address);
  if (line.level != high && line.requested && line.edges) {
    line.pending.push_back(high ? LineEdge::rising : LineEdge::falling);
  }
  line.level = high;
}

void FakeGpio::pulse(const LineAddress& address) { chatter(address, 2); }

void FakeGpio::chatter(const LineAddress& address, int count) {
  std::lock_guard lock(state_->mutex);
  Line& line = find(address);
  if (!line.requested || !line.edges) return;
  bool high = line.level;
  for (int index = 0; index < count; ++index) {
    high = !high;
    line.pending.push_back(high ? LineEdge::rising : LineEdge::falling);
  }
}

void FakeGpio::vanish_chip(const std::string& chip) {
  std::lock_guard lock(state_->mutex);
  Chip& vanished = state_->chips.at(chip);
  vanished.present = false;
  ++vanished.generation;
  for (Line& line : vanished.lines) {
    line.requested = false;
    line.pending.clear();
  }
}

void FakeGpio::restore_chip(const std::string& chip) {
  std::lock_guard lock(state_->mutex);
  state_->chips.at(chip).present = true;
}

void FakeGpio::fail_reads(const LineAddress& address, bool failing) {
  std::lock_guard lock(state_->mutex);
  find(address).fail_reads = failing;
}

void FakeGpio::fail_writes(const LineAddress& address, bool failing) {
  std::lock_guard lock(state_->mutex);
  find(address).fail_writes = failing;
}

void FakeGpio::hold(const LineAddress& address, const std::string& consumer) {
  std::lock_guard lock(state_->mutex);
  Line& line = find(address);
  line.requested = true;
  line.holder = consumer;
}

bool FakeGpio::level(const LineAddress& address) const {
  std::lock_guard lock(state_->mutex);
  return find(address).level;
}

bool FakeGpio::requested(const LineAddress& address) const {
  std::lock_guard lock(state_->mutex);
  return find(address).requested;
}

bool FakeGpio::requested_with_edges(const LineAddress& address) const {
  std::lock_guard lock(state_->mutex);
  const Line& line = find(address);
  return line.requested && line.edges;
}

bool FakeGpio::requested_as_output(const LineAddress& address) const {
  std::lock_guard lock(state_->mutex);
  const Line& line = find(address);
  return line.requested && line.output;
}

LineBias FakeGpio::bias(const LineAddress& address) const {
  std::lock_guard lock(state_->mutex);
  return find(address).bias;
}

std::vector<bool> FakeGpio::driven_levels(const LineAddress& address) const {
  std::lock_guard lock(state_->mutex);
  return find(address).driven;
}

std::size_t FakeGpio::pending_edges(const LineAddress& address) const {
  std::lock_guard lock(state_->mutex);
  return find(address).pending.size();
}

int FakeGpio::open_count(const LineAddress& address) const {
  std::lock_guard lock(state_->mutex);
  return find(address).opens;
}

std::vector<std::string> FakeGpio::journal() const {
  std::lock_guard lock(state_->mutex);
  return state_->journal;
}

LineResult<unsigned int> FakeGpio::claim(const LineAddress& address, const std::string& kind) {
  auto chip = state_->chips.find(address.chip);
  if (chip == state_->chips.end() || !chip->second.present) {
    return unexpected("chip '" + address.chip + "' cannot be opened: not found");
  }
  std::vector<Line>& lines = chip->second.lines;
  unsigned int offset = 0;
  if (const auto* name = std::get_if<std::string>(&address.line)) {
    while (offset < lines.size() && lines[offset].name != *name) ++offset;
    if (offset == lines.size()) return unexpected(describe(address) + " not found");
  } else {
    offset = std::get<unsigned int>(address.line);
    if (offset >= lines.size()) {
      return unexpected(describe(address) + " does not exist: the chip has " +
                        std::to_string(lines.size()) + " lines");
    }
  }
  Line& line = lines[offset];
  if (line.requested) {
    return unexpected(describe(address) + " is busy: already used by '" + line.holder + "'");
  }
  line.requested = true;
  line.holder = "firetrack";
  line.edges = kind == "edges";
  line.output = kind == "output";
  line.pending.clear();
  ++line.opens;
  return offset;
}

LineResult<std::unique_ptr<InputLine>> FakeGpio::open_input(const LineAddress& address,
                                                            LineBias bias) {
  std::lock_guard lock(state_->mutex);
  LineResult<unsigned int> offset = claim(address, "input");
  if (!offset) return unexpected(offset.error());
  find(address).bias = bias;
  return std::unique_ptr<InputLine>(
      new FakeInput(state_, address, offset.value(), state_->chips.at(address.chip).generation));
}

LineResult<std::unique_ptr<EventLine>> FakeGpio::open_edge_input(const LineAddress& address,
                                                                 LineBias bias) {
  std::lock_guard lock(state_->mutex);
  LineResult<unsigned int> offset = claim(address, "edges");
  if (!offset) return unexpected(offset.error());
  find(address).bias = bias;
  return std::unique_ptr<EventLine>(
      new FakeInput(state_, address, offset.value(), state_->chips.at(address.chip).generation));
}

LineResult<std::unique_ptr<OutputLine>> FakeGpio::open_output(const LineAddress& address,
                                                              bool initial_high) {
  std::lock_guard lock(state_->mutex);
  LineResult<unsigned int> offset = claim(address, "output");
  if (!offset) return unexpected(offset.error());
  Line& line = find(address);
  line.level = initial_high;
  line.driven.push_back(initial_high);
  return std::unique_ptr<OutputLine>(
      new FakeOutput(state_, address, offset.value(), state_->chips.at(address.chip).generation));
}

}  // namespace firetrack::drivers::testing
