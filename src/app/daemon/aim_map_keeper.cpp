#include "firetrack/app/daemon/aim_map_keeper.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>

namespace firetrack::app {

AimMapKeeper::AimMapKeeper(AimMapStore store, DaemonWarnings* warnings)
    : store_(std::move(store)), warnings_(warnings), writer_([this] { run(); }) {}

AimMapKeeper::~AimMapKeeper() { stop_writer(); }

void AimMapKeeper::stop_writer() {
  {
    const std::lock_guard lock(mutex_);
    stop_ = true;
    pending_.reset();
  }
  wake_.notify_all();
  if (writer_.joinable()) writer_.join();
}

void AimMapKeeper::save(const Learned& learned) {
  bool failed = false;
  try {
    store_.save(learned.map, learned.jet);
    spdlog::info("aim map saved: {} bins and {} jet pairs in {}", learned.map.bins().size(),
                 learned.jet.shots.size(), store_.path().string());
  } catch (const std::exception& error) {
    failed = true;
    ++failed_saves_;
    {
      const std::lock_guard lock(mutex_);
      last_error_ = error.what();
    }
    spdlog::error("aim map not saved: {}", error.what());
  }
  last_save_failed_.store(failed);
  if (warnings_) warnings_->set(DaemonWarning::aim_map_not_saved, failed);
}

void AimMapKeeper::run() {
  std::unique_lock lock(mutex_);
  for (;;) {
    wake_.wait(lock, [this] { return stop_ || pending_.has_value(); });
    if (!pending_) return;
    const Learned learned = std::move(*pending_);
    pending_.reset();
    lock.unlock();
    save(learned);
    lock.lock();
  }
}

namespace {

bool same_fit(const StoredJet& stored, const control::JetLearning& jet) {
  const auto& fit = jet.fit();
  if (!stored.drag_per_m || !fit) return !stored.drag_per_m && !fit;
  // The fit reached pair by pair and the one of all pairs at once meet at
  // the same minimum to far better than this; another configuration moves
  // it by more.
  const auto near = [](double a, double b) { return std::abs(a - b) <= 1e-3 * std::abs(b); };
  return near(*stored.drag_per_m, fit->drag_per_m) &&
         near(*stored.nozzle_velocity_coefficient, fit->nozzle_velocity_coefficient);
}

}  // namespace

void AimMapKeeper::load(control::Controller& controller) {
  LoadedAimMap loaded = store_.load();
  if (loaded.warning) spdlog::warn("aim map: {}", *loaded.warning);
  // The jet first: the bins are relative to it.
  control::JetLearning& jet = controller.jet_learning();
  if (!loaded.jet.shots.empty()) {
    jet.restore(loaded.jet.shots);
    if (jet.fit()) {
      spdlog::info(
          "learned jet: drag {:.4f} 1/m, velocity coefficient {:.3f}, reach {:.1f} m, "
          "from {} pairs in {}",
          jet.fit()->drag_per_m, jet.fit()->nozzle_velocity_coefficient, jet.reach_m(),
          jet.shots().size(), store_.path().string());
    }
  }
  if (loaded.map.empty()) return;
  if (!same_fit(loaded.jet, jet)) {
    // The pairs fit another jet now (the [jet] configuration or the fit's
    // bounds changed): the bins, relative to the stored one, would misaim.
    spdlog::warn(
        "aim map: the {} bins of {} are not used: they are relative to a learned jet "
        "that the stored pairs no longer fit with this configuration",
        loaded.map.bins().size(), store_.path().string());
    return;
  }
  try {
    controller.aim_map().restore(loaded.map.bins());
    spdlog::info("aim map: {} learned bins from {}", loaded.map.bins().size(),
                 store_.path().string());
  } catch (const std::exception& error) {
    spdlog::warn("aim map: {} not used: {}", store_.path().string(), error.what());
  }
}

void AimMapKeeper::after_cycle(control::Controller& controller, const DaemonStatus& status) {
  if (!loaded_) {
    // Before the first incident can aim: the first cycle is idle.
    loaded_ = true;
    load(controller);
    // What is on disk needs no saving.
    saved_revision_ = controller.aim_map().revision();
    saved_jet_revision_ = controller.jet_learning().revision();
  }
  // Mid-incident they change with each settled shot; once is enough,
  // after it.
  const control::AimMap& map = controller.aim_map();
  const control::JetLearning& jet = controller.jet_learning();
  if ((map.revision() != saved_revision_ || jet.revision() != saved_jet_revision_) &&
      !status.in_incident) {
    saved_revision_ = map.revision();
    saved_jet_revision_ = jet.revision();
    {
      const std::lock_guard lock(mutex_);
      pending_ = Learned{map, stored_jet(jet)};
    }
    wake_.notify_all();
  }
}

void AimMapKeeper::stopping(const control::Controller& controller,
                            std::chrono::steady_clock::time_point) {
  // The loop has stopped: writing here delays nothing that matters, once
  // the writer has finished what it was doing.
  stop_writer();
  if (loaded_) save({controller.aim_map(), stored_jet(controller.jet_learning())});
  // A text of its own, so that the journal's repeat check, which may hold
  // back the failures' own lines, never hides this one.
  if (failed_saves_.load() > 0) {
    const std::lock_guard lock(mutex_);
    if (last_save_failed_.load()) {
      spdlog::error(
          "aim map: not saved at stop, what was learned since the last good save is lost "
          "({} failed saves since start; the last: {})",
          failed_saves_.load(), last_error_);
    } else {
      spdlog::warn("aim map: saved at stop, after {} failed saves since start (the last: {})",
                   failed_saves_.load(), last_error_);
    }
  }
}

}  // namespace firetrack::app
