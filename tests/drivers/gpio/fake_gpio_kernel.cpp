#include "fake_gpio_kernel.hpp"

#include <sys/eventfd.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <deque>
#include <stdexcept>

namespace firetrack::drivers::testing {

namespace {

// The kernel keeps a consumer label of at most 31 characters.
constexpr std::size_t kMaxConsumerLength = 31;

std::int64_t monotonic_ns() {
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);
  return static_cast<std::int64_t>(now.tv_sec) * 1'000'000'000 + now.tv_nsec;
}

bool wants_edge(FakeEdges edges, bool rising) {
  return edges == FakeEdges::both ||
         (rising ? edges == FakeEdges::rising : edges == FakeEdges::falling);
}

// An output shows what this process drives; an input what the outside
// drives, or else what its bias pulls it to (low when floating).
bool electrical_level(const FakeLine& line) {
  if (line.output) return line.output_high;
  if (line.driven_high) return *line.driven_high;
  return line.bias == FakeBias::pull_up;
}

void wake(int fd) {
  const std::uint64_t one = 1;
  if (write(fd, &one, sizeof(one)) != static_cast<ssize_t>(sizeof(one))) {
    throw std::runtime_error("fake GPIO kernel: cannot signal an event fd");
  }
}

}  // namespace

struct FakeGpioKernel::Line {
  FakeLine state;
  Request* request = nullptr;  // this process's request, while granted
};

struct FakeGpioKernel::Chip {
  std::string name;
  std::string label;
  std::vector<Line> lines;
  bool gone = false;
  bool access_denied = false;
};

struct FakeGpioKernel::Request {
  std::shared_ptr<Chip> chip;
  unsigned int offset = 0;
  bool released = false;
  int event_fd = -1;  // edge requests only; counts the queued events
  std::deque<FakeEdgeEvent> queue;

  Request() = default;
  Request(const Request&) = delete;
  Request& operator=(const Request&) = delete;
  ~Request() { close_fd(); }
  void close_fd() {
    if (event_fd >= 0) close(event_fd);
    event_fd = -1;
  }
};

FakeGpioKernel& FakeGpioKernel::instance() {
  static FakeGpioKernel kernel;
  return kernel;
}

void FakeGpioKernel::reset() {
  std::lock_guard lock(mutex_);
  chips_.clear();
  calls_ = 0;
  unmodelled_calls_.clear();
}

void FakeGpioKernel::add_chip(const std::string& name, const std::string& label,
                              const std::vector<std::string>& line_names) {
  auto chip = std::make_shared<Chip>();
  chip->name = name;
  chip->label = label;
  for (const std::string& line_name : line_names) {
    Line line;
    line.state.name = line_name;
    chip->lines.push_back(std::move(line));
  }
  std::lock_guard lock(mutex_);
  if (auto old = chips_.find(name); old != chips_.end()) old->second->gone = true;
  chips_[name] = std::move(chip);
}

std::shared_ptr<FakeGpioKernel::Chip> FakeGpioKernel::find_locked(const std::string& chip) const {
  const auto found = chips_.find(chip);
  if (found == chips_.end()) throw std::invalid_argument("fake GPIO kernel: no chip " + chip);
  return found->second;
}

FakeGpioKernel::Line& FakeGpioKernel::line_locked(const std::string& chip,
                                                  unsigned int offset) const {
  std::shared_ptr<Chip> found = find_locked(chip);
  if (offset >= found->lines.size()) {
    throw std::invalid_argument("fake GPIO kernel: no line " + std::to_string(offset) + " on " +
                                chip);
  }
  return found->lines[offset];
}

void FakeGpioKernel::deny_access(const std::string& chip) {
  std::lock_guard lock(mutex_);
  find_locked(chip)->access_denied = true;
}

void FakeGpioKernel::hold_line(const std::string& chip, unsigned int offset,
                               const std::string& consumer) {
  std::lock_guard lock(mutex_);
  Line& line = line_locked(chip, offset);
  line.state.requested = true;
  line.state.consumer = consumer.substr(0, kMaxConsumerLength);
}

void FakeGpioKernel::remove_chip(const std::string& chip) {
  std::lock_guard lock(mutex_);
  std::shared_ptr<Chip> found = find_locked(chip);
  found->gone = true;
  chips_.erase(chip);
  // The kernel's poll on a dead device's request reports POLLHUP: wake
  // every poll, the read that follows fails with ENODEV.
  for (Line& line : found->lines) {
    if (line.request != nullptr && line.request->event_fd >= 0) wake(line.request->event_fd);
  }
}

void FakeGpioKernel::drive(const std::string& chip, unsigned int offset, std::optional<bool> high) {
  std::lock_guard lock(mutex_);
  Line& line = line_locked(chip, offset);
  const bool before = electrical_level(line.state);
  line.state.driven_high = high;
  queue_edge_locked(line, before);
}

void FakeGpioKernel::queue_edge_locked(Line& line, bool before) {
  const bool after = electrical_level(line.state);
  if (line.state.output || after == before || line.request == nullptr) return;
  Request& request = *line.request;
  // Edges are seen on the logical level, as the kernel reports them.
  const bool rising = after != line.state.active_low;
  if (request.event_fd < 0 || !wants_edge(line.state.edges, rising)) return;
  request.queue.push_back({rising, monotonic_ns()});
  wake(request.event_fd);
}

FakeLine FakeGpioKernel::line(const std::string& chip, unsigned int offset) const {
  std::lock_guard lock(mutex_);
  const Line& line = line_locked(chip, offset);
  FakeLine state = line.state;
  state.queued_edges = line.request != nullptr ? line.request->queue.size() : 0;
  return state;
}

bool FakeGpioKernel::level_high(const std::string& chip, unsigned int offset) const {
  std::lock_guard lock(mutex_);
  return electrical_level(line_locked(chip, offset).state);
}

int FakeGpioKernel::open_chip_handles() const {
  std::lock_guard lock(mutex_);
  return open_chip_handles_;
}

int FakeGpioKernel::polls_waiting() const {
  std::lock_guard lock(mutex_);
  return polls_waiting_;
}

std::vector<std::string> FakeGpioKernel::unmodelled_calls() const {
  std::lock_guard lock(mutex_);
  return unmodelled_calls_;
}

long FakeGpioKernel::calls() const {
  std::lock_guard lock(mutex_);
  return calls_;
}

int FakeGpioKernel::open_chip(const std::string& path, std::shared_ptr<Chip>& opened) {
  std::lock_guard lock(mutex_);
  const std::string prefix = "/dev/";
  if (path.rfind(prefix, 0) != 0) return ENOENT;
  const auto found = chips_.find(path.substr(prefix.size()));
  if (found == chips_.end()) return ENOENT;
  if (found->second->access_denied) return EACCES;
  opened = found->second;
  ++open_chip_handles_;
  return 0;
}

void FakeGpioKernel::close_chip(const std::shared_ptr<Chip>& chip) {
  std::lock_guard lock(mutex_);
  if (chip) --open_chip_handles_;
}

void FakeGpioKernel::chip_info(const Chip& chip, std::string& name, std::string& label,
                               unsigned int& line_count) const {
  std::lock_guard lock(mutex_);
  name = chip.name;
  label = chip.label;
  line_count = static_cast<unsigned int>(chip.lines.size());
}

std::vector<std::string> FakeGpioKernel::chip_paths() const {
  std::lock_guard lock(mutex_);
  std::vector<std::string> paths;
  for (const auto& [name, chip] : chips_) paths.push_back("/dev/" + name);
  return paths;
}

int FakeGpioKernel::line_info(const Chip& chip, unsigned int offset, FakeLine& info) const {
  std::lock_guard lock(mutex_);
  if (chip.gone) return ENODEV;
  if (offset >= chip.lines.size()) return EINVAL;
  info = chip.lines[offset].state;
  return 0;
}

int FakeGpioKernel::request(const std::shared_ptr<Chip>& chip, unsigned int offset,
                            const FakeRequestSpec& spec, std::shared_ptr<Request>& granted) {
  std::lock_guard lock(mutex_);
  if (chip->gone) return ENODEV;
  if (offset >= chip->lines.size()) return EINVAL;
  // The kernel takes a bias only with a direction to apply it to.
  if (spec.bias != FakeBias::as_is && !spec.set_direction) return EINVAL;
  Line& line = chip->lines[offset];
  if (line.state.requested) return EBUSY;
  auto request = std::make_shared<Request>();
  request->chip = chip;
  request->offset = offset;
  if (spec.edges != FakeEdges::none) {
    request->event_fd = eventfd(0, EFD_CLOEXEC | EFD_SEMAPHORE);
    if (request->event_fd < 0) return errno;
  }
  FakeLine& state = line.state;
  state.requested = true;
  state.consumer = spec.consumer.substr(0, kMaxConsumerLength);
  if (spec.set_direction) state.output = spec.output;
  state.active_low = spec.active_low;
  state.open_drain = spec.open_drain;
  state.open_source = spec.open_source;
  state.bias = spec.bias;
  state.edges = spec.edges;
  if (state.output) state.output_high = (spec.initial_value != 0) != spec.active_low;
  // A bias that moves a floating input queues no edge: detection starts
  // once the request is granted.
  line.request = request.get();
  granted = std::move(request);
  return 0;
}

void FakeGpioKernel::release(const std::shared_ptr<Request>& request) {
  std::lock_guard lock(mutex_);
  if (!request || request->released) return;
  request->released = true;
  request->close_fd();
  request->queue.clear();
  Line& line = request->chip->lines[request->offset];
  line.request = nullptr;
  FakeLine& state = line.state;
  state.requested = false;
  state.consumer.clear();
  state.active_low = false;
  state.open_drain = false;
  state.open_source = false;
  state.bias = FakeBias::as_is;
  state.edges = FakeEdges::none;
}

int FakeGpioKernel::get_value(const Request& request, int& value) const {
  std::lock_guard lock(mutex_);
  if (request.released) return EBADF;
  if (request.chip->gone) return ENODEV;
  const FakeLine& state = request.chip->lines[request.offset].state;
  value = electrical_level(state) != state.active_low ? 1 : 0;
  return 0;
}

int FakeGpioKernel::set_value(Request& request, int value) {
  std::lock_guard lock(mutex_);
  if (request.released) return EBADF;
  if (request.chip->gone) return ENODEV;
  // An edge request's fd takes no SET_LINE_VALUES ioctl.
  if (request.event_fd >= 0) return EINVAL;
  FakeLine& state = request.chip->lines[request.offset].state;
  if (!state.output) return EPERM;
  state.output_high = (value != 0) != state.active_low;
  return 0;
}

int FakeGpioKernel::event_fd(const Request& request) const {
  std::lock_guard lock(mutex_);
  return request.released ? -1 : request.event_fd;
}

int FakeGpioKernel::read_event(Request& request, FakeEdgeEvent& event) {
  std::lock_guard lock(mutex_);
  if (request.released || request.event_fd < 0) return EBADF;
  if (request.chip->gone) return ENODEV;
  // The kernel's read would block until an edge comes: a caller that reads
  // without a wait that reported one hangs there. Said, not hung.
  if (request.queue.empty()) {
    unmodelled_calls_.emplace_back("an edge read with no edge queued (blocks on the kernel)");
    return EAGAIN;
  }
  std::uint64_t count = 0;
  if (read(request.event_fd, &count, sizeof(count)) != static_cast<ssize_t>(sizeof(count))) {
    return errno;
  }
  event = request.queue.front();
  request.queue.pop_front();
  return 0;
}

void FakeGpioKernel::poll_started() {
  std::lock_guard lock(mutex_);
  ++polls_waiting_;
}

void FakeGpioKernel::poll_ended() {
  std::lock_guard lock(mutex_);
  --polls_waiting_;
}

void FakeGpioKernel::count_call() {
  std::lock_guard lock(mutex_);
  ++calls_;
}

void FakeGpioKernel::unmodelled(const char* function) {
  std::lock_guard lock(mutex_);
  ++calls_;
  unmodelled_calls_.emplace_back(function);
}

}  // namespace firetrack::drivers::testing
