// libgpiod 1.6's C API, as far as its C++ binding libgpiodcxx calls it
// (`nm -D --undefined-only libgpiodcxx.so.1`: these 40 functions), played
// over the in-memory kernel of fake_gpio_kernel.hpp. Linked into a test
// program, it makes the real libgpiodcxx, and so the real
// LibgpiodLineProvider, run against fake chips.
//
// Why these definitions win: libgpiodcxx.so.1 reaches every gpiod_*
// function through its PLT, resolved by the dynamic linker in the global
// scope, which is searched in load order: the executable first, then its
// libraries (libgpiodcxx, then libgpiod.so.2 which it needs). The static
// linker exports a function the executable defines to its dynamic symbol
// table because a shared library on the link line (libgpiodcxx) refers to
// it, and gpiod.h declares every one with default visibility. So the
// executable's definition is found before libgpiod's. It holds with the
// sanitizers too (GCC's libasan is just one more library after the
// executable). The same search serves libgpiod's calls to its own exported
// functions, so a function left out here would be libgpiod's, handed one of
// these handles: every one libgpiodcxx names is defined, the unused ones
// failing. TheTestProgramsDefinitionsAnswerLibgpiodcxxsCalls fails when the
// real library answers.
//
// The handles follow libgpiod 1.6: a chip handle makes one line handle per
// offset on first use and keeps it; a line handle caches the line's info
// (name, consumer, direction, bias), refreshed by gpiod_chip_get_line,
// gpiod_line_update and a granted request; errors come back as -1 or NULL
// with errno set. Bulk requests are made line by line and undone when one
// fails. The entry points the provider does not use (chip and line
// iterators, reconfiguring a granted line, reading several events at once)
// fail with ENOTSUP and are recorded: FakeGpioKernel::unmodelled_calls().

#include <gpiod.h>
#include <poll.h>

#include <cerrno>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "fake_gpio_kernel.hpp"

using firetrack::drivers::testing::FakeBias;
using firetrack::drivers::testing::FakeEdgeEvent;
using firetrack::drivers::testing::FakeEdges;
using firetrack::drivers::testing::FakeGpioKernel;
using firetrack::drivers::testing::FakeLine;
using firetrack::drivers::testing::FakeRequestSpec;

struct gpiod_chip {
  std::shared_ptr<FakeGpioKernel::Chip> device;
  std::string name;
  std::string label;
  unsigned int line_count = 0;
  std::vector<std::unique_ptr<gpiod_line>> lines;  // by offset, made on first use
};

struct gpiod_line {
  gpiod_chip* chip = nullptr;
  unsigned int offset = 0;
  FakeLine info;  // as of the last refresh
  std::shared_ptr<FakeGpioKernel::Request> request;
  bool events = false;
};

namespace {

FakeGpioKernel& kernel() {
  FakeGpioKernel& fake = FakeGpioKernel::instance();
  fake.count_call();
  return fake;
}

template <typename T>
T fail(int error, T result) {
  errno = error;
  return result;
}

int refresh(gpiod_line* line) {
  const int error =
      FakeGpioKernel::instance().line_info(*line->chip->device, line->offset, line->info);
  return error == 0 ? 0 : fail(error, -1);
}

bool same_chip(const gpiod_line_bulk* bulk) {
  for (unsigned int i = 1; i < bulk->num_lines; ++i) {
    if (bulk->lines[i]->chip != bulk->lines[0]->chip) return fail(EINVAL, false);
  }
  return bulk->num_lines > 0 || fail(EINVAL, false);
}

bool all_requested(const gpiod_line_bulk* bulk) {
  for (unsigned int i = 0; i < bulk->num_lines; ++i) {
    if (!bulk->lines[i]->request) return fail(EPERM, false);
  }
  return true;
}

FakeBias bias_of(int flags) {
  if (flags & GPIOD_LINE_REQUEST_FLAG_BIAS_DISABLE) return FakeBias::disabled;
  if (flags & GPIOD_LINE_REQUEST_FLAG_BIAS_PULL_UP) return FakeBias::pull_up;
  if (flags & GPIOD_LINE_REQUEST_FLAG_BIAS_PULL_DOWN) return FakeBias::pull_down;
  return FakeBias::as_is;
}

// The kernel request a libgpiod request type and flags make, or EINVAL.
int request_spec(const gpiod_line_request_config& config, FakeRequestSpec& spec) {
  spec.consumer = config.consumer != nullptr ? config.consumer : "";
  spec.bias = bias_of(config.flags);
  spec.active_low = (config.flags & GPIOD_LINE_REQUEST_FLAG_ACTIVE_LOW) != 0;
  spec.open_drain = (config.flags & GPIOD_LINE_REQUEST_FLAG_OPEN_DRAIN) != 0;
  spec.open_source = (config.flags & GPIOD_LINE_REQUEST_FLAG_OPEN_SOURCE) != 0;
  switch (config.request_type) {
    case GPIOD_LINE_REQUEST_DIRECTION_AS_IS:
      spec.set_direction = false;
      break;
    case GPIOD_LINE_REQUEST_DIRECTION_INPUT:
      break;
    case GPIOD_LINE_REQUEST_DIRECTION_OUTPUT:
      spec.output = true;
      break;
    case GPIOD_LINE_REQUEST_EVENT_RISING_EDGE:
      spec.edges = FakeEdges::rising;
      break;
    case GPIOD_LINE_REQUEST_EVENT_FALLING_EDGE:
      spec.edges = FakeEdges::falling;
      break;
    case GPIOD_LINE_REQUEST_EVENT_BOTH_EDGES:
      spec.edges = FakeEdges::both;
      break;
    default:
      return EINVAL;
  }
  // As libgpiod checks before asking the kernel.
  if ((spec.open_drain || spec.open_source) && !spec.output) return EINVAL;
  if (spec.open_drain && spec.open_source) return EINVAL;
  return 0;
}

void release_line(gpiod_line* line) {
  if (!line->request) return;
  FakeGpioKernel::instance().release(line->request);
  line->request.reset();
  line->events = false;
}

gpiod_chip* open_path(const std::string& path) {
  FakeGpioKernel& fake = FakeGpioKernel::instance();
  std::shared_ptr<FakeGpioKernel::Chip> device;
  if (const int error = fake.open_chip(path, device); error != 0) return fail(error, nullptr);
  auto chip = std::make_unique<gpiod_chip>();
  chip->device = std::move(device);
  fake.chip_info(*chip->device, chip->name, chip->label, chip->line_count);
  return chip.release();
}

bool is_number(const char* text) {
  for (; *text != '\0'; ++text) {
    if (*text < '0' || *text > '9') return false;
  }
  return true;
}

}  // namespace

extern "C" {

// ---- Chips ------------------------------------------------------------------

gpiod_chip* gpiod_chip_open(const char* path) {
  kernel();
  return open_path(path);
}

gpiod_chip* gpiod_chip_open_by_name(const char* name) {
  kernel();
  return open_path(std::string("/dev/") + name);
}

gpiod_chip* gpiod_chip_open_by_number(unsigned int number) {
  kernel();
  return open_path("/dev/gpiochip" + std::to_string(number));
}

// As libgpiod 1.6's helpers do it: every chip is opened to read its label,
// so one chip that cannot be opened fails the whole search with its errno.
gpiod_chip* gpiod_chip_open_by_label(const char* label) {
  for (const std::string& path : kernel().chip_paths()) {
    gpiod_chip* chip = open_path(path);
    if (chip == nullptr) return nullptr;
    if (chip->label == label) return chip;
    gpiod_chip_close(chip);
  }
  return fail(ENOENT, nullptr);
}

// As libgpiod 1.6's helpers do it: a number, else a label, else a name or a
// /dev path.
gpiod_chip* gpiod_chip_open_lookup(const char* description) {
  kernel();
  if (is_number(description))
    return gpiod_chip_open_by_number(static_cast<unsigned int>(std::stoul(description)));
  if (gpiod_chip* chip = gpiod_chip_open_by_label(description)) return chip;
  if (std::string(description).rfind("/dev/", 0) == 0) return gpiod_chip_open(description);
  return gpiod_chip_open_by_name(description);
}

void gpiod_chip_close(gpiod_chip* chip) {
  FakeGpioKernel& fake = kernel();
  for (const std::unique_ptr<gpiod_line>& line : chip->lines) {
    if (line) release_line(line.get());
  }
  fake.close_chip(chip->device);
  delete chip;
}

const char* gpiod_chip_name(gpiod_chip* chip) {
  kernel();
  return chip->name.c_str();
}

const char* gpiod_chip_label(gpiod_chip* chip) {
  kernel();
  return chip->label.c_str();
}

unsigned int gpiod_chip_num_lines(gpiod_chip* chip) {
  kernel();
  return chip->line_count;
}

gpiod_line* gpiod_chip_get_line(gpiod_chip* chip, unsigned int offset) {
  kernel();
  if (offset >= chip->line_count) return fail(EINVAL, nullptr);
  if (chip->lines.empty()) chip->lines.resize(chip->line_count);
  std::unique_ptr<gpiod_line>& line = chip->lines[offset];
  if (!line) {
    line = std::make_unique<gpiod_line>();
    line->chip = chip;
    line->offset = offset;
  }
  if (refresh(line.get()) != 0) return nullptr;
  return line.get();
}

gpiod_line* gpiod_chip_find_line(gpiod_chip* chip, const char* name) {
  kernel();
  for (unsigned int offset = 0; offset < chip->line_count; ++offset) {
    gpiod_line* line = gpiod_chip_get_line(chip, offset);
    if (line == nullptr) return nullptr;
    if (!line->info.name.empty() && line->info.name == name) return line;
  }
  return fail(ENOENT, nullptr);
}

gpiod_chip_iter* gpiod_chip_iter_new() {
  kernel().unmodelled("gpiod_chip_iter_new");
  return fail(ENOTSUP, nullptr);
}

gpiod_chip* gpiod_chip_iter_next_noclose(gpiod_chip_iter*) {
  kernel().unmodelled("gpiod_chip_iter_next_noclose");
  return fail(ENOTSUP, nullptr);
}

void gpiod_chip_iter_free_noclose(gpiod_chip_iter*) {
  kernel().unmodelled("gpiod_chip_iter_free_noclose");
}

// ---- Line info (cached in the handle) ---------------------------------------

unsigned int gpiod_line_offset(gpiod_line* line) {
  kernel();
  return line->offset;
}

const char* gpiod_line_name(gpiod_line* line) {
  kernel();
  return line->info.name.empty() ? nullptr : line->info.name.c_str();
}

const char* gpiod_line_consumer(gpiod_line* line) {
  kernel();
  return line->info.consumer.empty() ? nullptr : line->info.consumer.c_str();
}

int gpiod_line_direction(gpiod_line* line) {
  kernel();
  return line->info.output ? GPIOD_LINE_DIRECTION_OUTPUT : GPIOD_LINE_DIRECTION_INPUT;
}

int gpiod_line_active_state(gpiod_line* line) {
  kernel();
  return line->info.active_low ? GPIOD_LINE_ACTIVE_STATE_LOW : GPIOD_LINE_ACTIVE_STATE_HIGH;
}

int gpiod_line_bias(gpiod_line* line) {
  kernel();
  switch (line->info.bias) {
    case FakeBias::disabled:
      return GPIOD_LINE_BIAS_DISABLE;
    case FakeBias::pull_up:
      return GPIOD_LINE_BIAS_PULL_UP;
    case FakeBias::pull_down:
      return GPIOD_LINE_BIAS_PULL_DOWN;
    case FakeBias::as_is:
      break;
  }
  return GPIOD_LINE_BIAS_AS_IS;
}

bool gpiod_line_is_used(gpiod_line* line) {
  kernel();
  return line->info.requested;
}

bool gpiod_line_is_open_drain(gpiod_line* line) {
  kernel();
  return line->info.open_drain;
}

bool gpiod_line_is_open_source(gpiod_line* line) {
  kernel();
  return line->info.open_source;
}

int gpiod_line_update(gpiod_line* line) {
  kernel();
  return refresh(line);
}

gpiod_line_iter* gpiod_line_iter_new(gpiod_chip*) {
  kernel().unmodelled("gpiod_line_iter_new");
  return fail(ENOTSUP, nullptr);
}

gpiod_line* gpiod_line_iter_next(gpiod_line_iter*) {
  kernel().unmodelled("gpiod_line_iter_next");
  return fail(ENOTSUP, nullptr);
}

void gpiod_line_iter_free(gpiod_line_iter*) { kernel().unmodelled("gpiod_line_iter_free"); }

// ---- Requests -----------------------------------------------------------------

int gpiod_line_request_bulk(gpiod_line_bulk* bulk, const gpiod_line_request_config* config,
                            const int* default_values) {
  FakeGpioKernel& fake = kernel();
  if (!same_chip(bulk)) return -1;
  for (unsigned int i = 0; i < bulk->num_lines; ++i) {
    if (bulk->lines[i]->request) return fail(EBUSY, -1);
  }
  FakeRequestSpec spec;
  if (const int error = request_spec(*config, spec); error != 0) return fail(error, -1);
  for (unsigned int i = 0; i < bulk->num_lines; ++i) {
    gpiod_line* line = bulk->lines[i];
    spec.initial_value = spec.output && default_values != nullptr ? default_values[i] : 0;
    const int error = fake.request(line->chip->device, line->offset, spec, line->request);
    if (error == 0) line->events = spec.edges != FakeEdges::none;
    if (error != 0 || refresh(line) != 0) {
      const int reason = error != 0 ? error : errno;
      for (unsigned int undo = 0; undo <= i; ++undo) release_line(bulk->lines[undo]);
      return fail(reason, -1);
    }
  }
  return 0;
}

void gpiod_line_release_bulk(gpiod_line_bulk* bulk) {
  kernel();
  for (unsigned int i = 0; i < bulk->num_lines; ++i) release_line(bulk->lines[i]);
}

bool gpiod_line_is_requested(gpiod_line* line) {
  kernel();
  return line->request != nullptr;
}

// ---- Values -------------------------------------------------------------------

int gpiod_line_get_value_bulk(gpiod_line_bulk* bulk, int* values) {
  FakeGpioKernel& fake = kernel();
  if (!same_chip(bulk) || !all_requested(bulk)) return -1;
  for (unsigned int i = 0; i < bulk->num_lines; ++i) {
    if (const int error = fake.get_value(*bulk->lines[i]->request, values[i]); error != 0) {
      return fail(error, -1);
    }
  }
  return 0;
}

int gpiod_line_set_value_bulk(gpiod_line_bulk* bulk, const int* values) {
  FakeGpioKernel& fake = kernel();
  if (!same_chip(bulk) || !all_requested(bulk)) return -1;
  for (unsigned int i = 0; i < bulk->num_lines; ++i) {
    const int value = values != nullptr && values[i] != 0 ? 1 : 0;
    if (const int error = fake.set_value(*bulk->lines[i]->request, value); error != 0) {
      return fail(error, -1);
    }
  }
  return 0;
}

int gpiod_line_set_config_bulk(gpiod_line_bulk*, int, int, const int*) {
  kernel().unmodelled("gpiod_line_set_config_bulk");
  return fail(ENOTSUP, -1);
}

int gpiod_line_set_flags_bulk(gpiod_line_bulk*, int) {
  kernel().unmodelled("gpiod_line_set_flags_bulk");
  return fail(ENOTSUP, -1);
}

int gpiod_line_set_direction_input_bulk(gpiod_line_bulk*) {
  kernel().unmodelled("gpiod_line_set_direction_input_bulk");
  return fail(ENOTSUP, -1);
}

int gpiod_line_set_direction_output_bulk(gpiod_line_bulk*, const int*) {
  kernel().unmodelled("gpiod_line_set_direction_output_bulk");
  return fail(ENOTSUP, -1);
}

// ---- Edge events ------------------------------------------------------------

// A real ppoll on the requests' event fds, as libgpiod does.
int gpiod_line_event_wait_bulk(gpiod_line_bulk* bulk, const timespec* timeout,
                               gpiod_line_bulk* event_bulk) {
  FakeGpioKernel& fake = kernel();
  if (!same_chip(bulk) || !all_requested(bulk)) return -1;
  std::vector<pollfd> fds(bulk->num_lines);
  for (unsigned int i = 0; i < bulk->num_lines; ++i) {
    // A value request's fd polls ready at once on the kernel: a misuse the
    // fake does not model.
    if (!bulk->lines[i]->events) {
      fake.unmodelled("gpiod_line_event_wait_bulk on a line without edge detection");
      return fail(ENOTSUP, -1);
    }
    fds[i] = {fake.event_fd(*bulk->lines[i]->request), POLLIN | POLLPRI, 0};
  }
  fake.poll_started();
  const int ready = ppoll(fds.data(), fds.size(), timeout, nullptr);
  const int poll_error = errno;
  fake.poll_ended();
  if (ready < 0) return fail(poll_error, -1);
  if (ready == 0) return 0;
  if (event_bulk != nullptr) event_bulk->num_lines = 0;
  for (unsigned int i = 0; i < bulk->num_lines; ++i) {
    if (fds[i].revents == 0) continue;
    if (fds[i].revents & POLLNVAL) return fail(EINVAL, -1);
    if (event_bulk != nullptr) event_bulk->lines[event_bulk->num_lines++] = bulk->lines[i];
  }
  return 1;
}

int gpiod_line_event_read(gpiod_line* line, gpiod_line_event* event) {
  FakeGpioKernel& fake = kernel();
  if (!line->events) return fail(EPERM, -1);
  FakeEdgeEvent edge;
  if (const int error = fake.read_event(*line->request, edge); error != 0) return fail(error, -1);
  event->event_type = edge.rising ? GPIOD_LINE_EVENT_RISING_EDGE : GPIOD_LINE_EVENT_FALLING_EDGE;
  event->ts.tv_sec = static_cast<time_t>(edge.timestamp_ns / 1'000'000'000);
  event->ts.tv_nsec = static_cast<long>(edge.timestamp_ns % 1'000'000'000);
  return 0;
}

int gpiod_line_event_read_multiple(gpiod_line*, gpiod_line_event*, unsigned int) {
  kernel().unmodelled("gpiod_line_event_read_multiple");
  return fail(ENOTSUP, -1);
}

int gpiod_line_event_get_fd(gpiod_line* line) {
  FakeGpioKernel& fake = kernel();
  if (!line->events) return fail(EPERM, -1);
  return fake.event_fd(*line->request);
}

}  // extern "C"
