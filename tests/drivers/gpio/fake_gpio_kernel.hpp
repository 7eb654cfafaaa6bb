#pragma once
// An in-memory GPIO "kernel" for the libgpiod provider's tests: named chips
// with named lines, what the GPIO character device (uAPI v1, the one
// libgpiod 1.6 uses) keeps for each line (consumer, direction, bias,
// active-low, edge detection, level) and a queue of edge events per edge
// request, readable through a real eventfd so that a wait is a real poll.
// fake_libgpiod.cpp plays libgpiod's C library over it; the tests drive it
// as the outside world would (a level on an input pin, another process
// holding a line, a chip without access rights, a chip unplugged).
//
// Modelled as the kernel does it: a requested line is busy for every other
// request (EBUSY, its consumer visible in the line info); an input's level
// is what the outside drives, or else what its bias pulls it to; an edge is
// queued only on a line requested for that edge; a released line keeps its
// direction and level and loses its consumer, bias and edge detection; an
// unplugged chip answers every call on an open handle with ENODEV (a poll
// on its event requests reports ready, as the kernel's POLLHUP does) and is
// not found when opened again; plugged back it is a new device.
// An edge read with nothing queued, which blocks on the kernel, fails with
// EAGAIN and is recorded as a misuse (unmodelled_calls), so that a test
// says so instead of hanging.
// Not modelled: open drain/source electrics, debounce, line-info watches,
// uAPI v2, the kernel's 16-event FIFO limit, and several processes (a line
// held elsewhere is just a consumer name: hold_line).

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace firetrack::drivers::testing {

enum class FakeBias { as_is, disabled, pull_up, pull_down };
enum class FakeEdges { none, rising, falling, both };

// One line as the kernel knows it, for the tests to look at.
struct FakeLine {
  std::string name;
  std::string consumer;  // empty while free
  bool requested = false;
  bool output = false;
  bool active_low = false;
  bool open_drain = false;
  bool open_source = false;
  FakeBias bias = FakeBias::as_is;
  FakeEdges edges = FakeEdges::none;
  bool output_high = false;         // the level this process drives on an output
  std::optional<bool> driven_high;  // what the outside drives on the pin, if anything
  std::size_t queued_edges = 0;     // waiting in the request's queue
};

struct FakeEdgeEvent {
  bool rising = false;
  std::int64_t timestamp_ns = 0;  // CLOCK_MONOTONIC, as the kernel stamps them
};

// What a request asks for (GPIO_GET_LINEHANDLE_IOCTL or _LINEEVENT_IOCTL).
struct FakeRequestSpec {
  std::string consumer;
  bool set_direction = true;  // false: as-is
  bool output = false;
  int initial_value = 0;  // logical, outputs only
  FakeEdges edges = FakeEdges::none;
  FakeBias bias = FakeBias::as_is;
  bool active_low = false;
  bool open_drain = false;
  bool open_source = false;
};

class FakeGpioKernel {
 public:
  struct Chip;
  struct Request;

  // The one kernel of the test process (libgpiod's entry points are global).
  static FakeGpioKernel& instance();

  // ---- The outside world, for the tests ----------------------------------
  // Forgets every chip; handles still open keep their dead chip.
  void reset();
  // Plugs a chip in at /dev/<name>, its lines named in offset order ("" for
  // an unnamed line). A chip of the same name plugged in again is a new device.
  void add_chip(const std::string& name, const std::string& label,
                const std::vector<std::string>& line_names);
  // Opening /dev/<name> fails with EACCES (the device node's permissions).
  void deny_access(const std::string& chip);
  // Another process holds the line under `consumer`.
  void hold_line(const std::string& chip, unsigned int offset, const std::string& consumer);
  // Unplugs the chip: see the header comment.
  void remove_chip(const std::string& chip);
  // The outside drives the pin (nullopt: lets it float to its bias). An
  // input that changes level queues an edge where its request asks for one.
  void drive(const std::string& chip, unsigned int offset, std::optional<bool> high);
  FakeLine line(const std::string& chip, unsigned int offset) const;
  // The electrical level of the pin.
  bool level_high(const std::string& chip, unsigned int offset) const;
  // Chips opened through the fake and not yet closed.
  int open_chip_handles() const;
  // Polls under way on an event request right now.
  int polls_waiting() const;
  // Calls the fake does not model that were made anyway: libgpiod entry
  // points it leaves out (each fails with ENOTSUP) and reads that would
  // block forever. A test asserts there were none.
  std::vector<std::string> unmodelled_calls() const;
  // How many libgpiod entry points of the fake were called in all.
  long calls() const;

  // ---- The character device, for fake_libgpiod.cpp ----------------------
  // Each returns 0 or an errno value, as the syscall it stands for.
  int open_chip(const std::string& path, std::shared_ptr<Chip>& opened);
  void close_chip(const std::shared_ptr<Chip>& chip);
  // The chip's name, label and line count (GPIO_GET_CHIPINFO_IOCTL).
  void chip_info(const Chip& chip, std::string& name, std::string& label,
                 unsigned int& line_count) const;
  // Every device /dev/gpiochip* would list now, by path, in name order.
  std::vector<std::string> chip_paths() const;
  int line_info(const Chip& chip, unsigned int offset, FakeLine& info) const;
  int request(const std::shared_ptr<Chip>& chip, unsigned int offset, const FakeRequestSpec& spec,
              std::shared_ptr<Request>& granted);
  void release(const std::shared_ptr<Request>& request);
  int get_value(const Request& request, int& value) const;
  int set_value(Request& request, int value);
  // The request's event fd (readable while an edge waits), or -1.
  int event_fd(const Request& request) const;
  int read_event(Request& request, FakeEdgeEvent& event);
  // Brackets a poll on an event request, for polls_waiting().
  void poll_started();
  void poll_ended();
  void count_call();
  void unmodelled(const char* function);

 private:
  FakeGpioKernel() = default;
  struct Line;
  std::shared_ptr<Chip> find_locked(const std::string& chip) const;
  Line& line_locked(const std::string& chip, unsigned int offset) const;
  // Queues the edge an input's level change from `before` makes, if asked for.
  void queue_edge_locked(Line& line, bool before);

  mutable std::mutex mutex_;
  std::map<std::string, std::shared_ptr<Chip>> chips_;  // plugged in, by name
  int open_chip_handles_ = 0;
  int polls_waiting_ = 0;
  long calls_ = 0;
  std::vector<std::string> unmodelled_calls_;
};

}  // namespace firetrack::drivers::testing
