#include "firetrack/app/daemon/test_shot_writer.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <ctime>
#include <iomanip>
#include <sstream>
#include <system_error>

#include "firetrack/common/durable_file.hpp"

namespace firetrack::app {
namespace {

// UTC now, for a file name ("20261214T231500Z") and for people.
std::string utc_now(const char* format) {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm utc{};
  gmtime_r(&now, &utc);
  std::ostringstream text;
  text << std::put_time(&utc, format);
  return text.str();
}

}  // namespace

std::string format_shots_file(const control::TestShotRun& run, std::string_view written_at) {
  std::ostringstream out;
  out << std::setprecision(10);
  out << "# firetrack test shots, sequence " << run.run << ": " << name(run.phase);
  if (run.phase == control::TestShotPhase::aborted) out << " (" << run.abort_reason << ")";
  out << "\n# " << run.shots.size() << " of " << run.planned << " planned shots fired; written "
      << written_at << " by firetrackd\n"
      << "# Fit with: firetrack-calibrate fit-compensation --config FILE --shots THIS_FILE\n";
  std::size_t index = 0;
  for (const control::TestShotResult& shot : run.shots) {
    ++index;
    if (!shot.landing_m) {
      out << "\n# shot " << index << ": theta1 " << shot.command.theta1_deg << " theta2 "
          << shot.command.theta2_deg << " deg: no settled landing point in view\n";
      continue;
    }
    out << "\n[[shot]]  # " << index << "\n"
        << "theta1_deg = " << shot.command.theta1_deg << "\n"
        << "theta2_deg = " << shot.command.theta2_deg << "\n"
        << "x_m = " << shot.landing_m->x() << "\n"
        << "y_m = " << shot.landing_m->y() << "\n";
  }
  return out.str();
}

TestShotWriter::TestShotWriter(std::filesystem::path directory)
    : directory_(std::move(directory)), writer_([this] { run(); }) {}

TestShotWriter::~TestShotWriter() { stop_writer(); }

void TestShotWriter::stop_writer() {
  {
    const std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  if (writer_.joinable()) writer_.join();
}

void TestShotWriter::run() {
  std::unique_lock lock(mutex_);
  for (;;) {
    wake_.wait(lock, [this] { return stop_ || pending_.has_value(); });
    // A file still pending at stop is written before the thread ends.
    if (!pending_) return;
    const control::TestShotRun shots = std::move(*pending_);
    pending_.reset();
    lock.unlock();
    write(shots);
    lock.lock();
  }
}

void TestShotWriter::write(const control::TestShotRun& run) {
  std::ostringstream name;
  name << "test-shots-" << utc_now("%Y%m%dT%H%M%SZ") << "-" << run.run << ".toml";
  const std::filesystem::path path = directory_ / name.str();
  try {
    std::error_code error;
    std::filesystem::create_directories(directory_, error);
    if (error) {
      throw std::runtime_error("cannot create " + directory_.string() + ": " + error.message());
    }
    write_file_durably(path, format_shots_file(run, utc_now("%Y-%m-%d %H:%M:%S UTC")));
    spdlog::info("test shots: {} written", path.string());
  } catch (const std::exception& error) {
    spdlog::error("test shots: file not written: {}", error.what());
  }
}

void TestShotWriter::after_cycle(control::Controller& controller, const DaemonStatus&) {
  const control::TestShotRun& run = controller.test_shots();
  if (run.run == 0 || run.run == handled_run_) return;
  if (run.phase == control::TestShotPhase::running && announced_run_ != run.run) {
    announced_run_ = run.run;
    spdlog::info("test shots: sequence {} started, {} shots", run.run, run.planned);
  }
  for (; logged_shots_ < run.shots.size(); ++logged_shots_) {
    const control::TestShotResult& shot = run.shots[logged_shots_];
    if (shot.landing_m) {
      spdlog::info("test shot {}/{}: theta1 {:.2f} theta2 {:.2f} deg landed at ({:.2f}, {:.2f}) m",
                   logged_shots_ + 1, run.planned, shot.command.theta1_deg, shot.command.theta2_deg,
                   shot.landing_m->x(), shot.landing_m->y());
    } else {
      spdlog::warn("test shot {}/{}: theta1 {:.2f} theta2 {:.2f} deg: no settled landing point",
                   logged_shots_ + 1, run.planned, shot.command.theta1_deg,
                   shot.command.theta2_deg);
    }
  }
  if (run.phase == control::TestShotPhase::running) return;
  handled_run_ = run.run;
  logged_shots_ = 0;
  if (run.phase == control::TestShotPhase::aborted) {
    spdlog::warn("test shots: sequence {} aborted after {} of {} shots: {}", run.run,
                 run.shots.size(), run.planned, run.abort_reason);
  } else {
    spdlog::info("test shots: sequence {} complete, {} shots", run.run, run.shots.size());
  }
  // A refusal fired nothing: no file.
  if (run.shots.empty()) return;
  {
    const std::lock_guard lock(mutex_);
    pending_ = run;
  }
  wake_.notify_all();
}

void TestShotWriter::stopping(const control::Controller& controller,
                              std::chrono::steady_clock::time_point) {
  // A sequence cut short by the stop still leaves its shots.
  const control::TestShotRun& run = controller.test_shots();
  if (run.run != 0 && run.run != handled_run_ && !run.shots.empty()) {
    control::TestShotRun cut = run;
    if (cut.phase == control::TestShotPhase::running) {
      cut.phase = control::TestShotPhase::aborted;
      cut.abort_reason = "the daemon stopped";
    }
    handled_run_ = run.run;
    const std::lock_guard lock(mutex_);
    pending_ = std::move(cut);
  }
  wake_.notify_all();
  stop_writer();
}

}  // namespace firetrack::app
