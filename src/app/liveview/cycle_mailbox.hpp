#pragma once
// One slot between the control thread and the encoder. The control thread
// only ever tries the lock: while the encoder holds the slot (it draws and
// encodes from it in place) the copy is dropped rather than waited for.

#include <condition_variable>
#include <mutex>

#include "cycle_copy.hpp"

namespace firetrack::app::liveview {

class CycleMailbox {
 public:
  enum class Posted {
    posted,    // into an empty slot
    replaced,  // over a copy the encoder had not taken yet (that one is lost)
    busy,      // the encoder holds the slot: nothing copied
  };

  // Control thread: never waits. `fill(CycleCopy&)` runs with the slot held.
  template <typename Fill>
  Posted post(Fill&& fill) {
    std::unique_lock<std::mutex> lock(mutex_, std::try_to_lock);
    if (!lock.owns_lock()) return Posted::busy;
    const bool was_full = full_;
    fill(slot_);
    full_ = true;
    lock.unlock();
    posted_.notify_one();
    return was_full ? Posted::replaced : Posted::posted;
  }

  // Encoder: waits for a copy and runs `use(CycleCopy&)` with the slot held;
  // false once stopped.
  template <typename Use>
  bool take(Use&& use) {
    std::unique_lock<std::mutex> lock(mutex_);
    posted_.wait(lock, [this] { return full_ || stopped_; });
    if (stopped_) return false;
    use(slot_);
    full_ = false;
    slot_.timeline_changed = false;
    return true;
  }

  void stop() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopped_ = true;
    }
    posted_.notify_all();
  }

 private:
  std::mutex mutex_;
  std::condition_variable posted_;
  CycleCopy slot_;
  bool full_ = false;
  bool stopped_ = false;
};

}  // namespace firetrack::app::liveview
