#pragma once
// A bounded lock-free queue (D. Vyukov's array queue): any thread pushes,
// any thread pops, none ever waits. A full queue refuses the push; the
// item stays with the caller.

#include <atomic>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <new>
#include <type_traits>
#include <utility>

namespace firetrack::app::records::detail {

template <typename T>
class BoundedQueue {
  // A push must not fail once it has claimed its cell.
  static_assert(std::is_nothrow_move_assignable_v<T>);

 public:
  explicit BoundedQueue(std::size_t capacity)
      : capacity_(std::bit_ceil(capacity < 2 ? std::size_t{2} : capacity)),
        mask_(capacity_ - 1),
        cells_(std::make_unique<Cell[]>(capacity_)) {
    for (std::size_t index = 0; index < capacity_; ++index) {
      cells_[index].sequence.store(index, std::memory_order_relaxed);
    }
  }

  std::size_t capacity() const { return capacity_; }

  // `keep_free` cells are left for pushes that pass a smaller one (so that
  // the start and end of an incident find room where its events do not).
  bool try_push(T& value, std::size_t keep_free = 0) {
    std::size_t position = enqueue_.load(std::memory_order_relaxed);
    Cell* cell = nullptr;
    for (;;) {
      // A stale `position` (another producer moved on) is caught below.
      const std::size_t dequeued = dequeue_.load(std::memory_order_acquire);
      if (position >= dequeued && position - dequeued + keep_free >= capacity_) return false;
      cell = &cells_[position & mask_];
      const std::size_t sequence = cell->sequence.load(std::memory_order_acquire);
      const auto difference =
          static_cast<std::intptr_t>(sequence) - static_cast<std::intptr_t>(position);
      if (difference == 0) {
        if (enqueue_.compare_exchange_weak(position, position + 1, std::memory_order_relaxed)) {
          break;
        }
      } else if (difference < 0) {
        return false;
      } else {
        position = enqueue_.load(std::memory_order_relaxed);
      }
    }
    cell->value = std::move(value);
    cell->sequence.store(position + 1, std::memory_order_release);
    return true;
  }

  bool try_pop(T& value) {
    std::size_t position = dequeue_.load(std::memory_order_relaxed);
    Cell* cell = nullptr;
    for (;;) {
      cell = &cells_[position & mask_];
      const std::size_t sequence = cell->sequence.load(std::memory_order_acquire);
      const auto difference =
          static_cast<std::intptr_t>(sequence) - static_cast<std::intptr_t>(position + 1);
      if (difference == 0) {
        if (dequeue_.compare_exchange_weak(position, position + 1, std::memory_order_relaxed)) {
          break;
        }
      } else if (difference < 0) {
        return false;
      } else {
        position = dequeue_.load(std::memory_order_relaxed);
      }
    }
    value = std::move(cell->value);
    cell->value = T{};
    cell->sequence.store(position + capacity_, std::memory_order_release);
    return true;
  }

 private:
  struct Cell {
    std::atomic<std::size_t> sequence{0};
    T value{};
  };

  std::size_t capacity_;
  std::size_t mask_;
  std::unique_ptr<Cell[]> cells_;
  alignas(64) std::atomic<std::size_t> enqueue_{0};
  alignas(64) std::atomic<std::size_t> dequeue_{0};
};

}  // namespace firetrack::app::records::detail
