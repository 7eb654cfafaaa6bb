#pragma once
// A value or the reason there is none. C++20 has no std::expected; this is the
// small subset the project needs, so that the control cycle can report
// failures as values instead of throwing.

#include <cassert>
#include <utility>
#include <variant>

namespace firetrack {

template <typename E>
struct Unexpected {
  E error;
};

template <typename E>
Unexpected<E> unexpected(E error) {
  return Unexpected<E>{std::move(error)};
}

template <typename T, typename E>
class Expected {
 public:
  Expected(T value) : storage_(std::in_place_index<0>, std::move(value)) {}
  Expected(Unexpected<E> failure) : storage_(std::in_place_index<1>, std::move(failure.error)) {}

  bool has_value() const { return storage_.index() == 0; }
  explicit operator bool() const { return has_value(); }

  const T& value() const {
    assert(has_value());
    return std::get<0>(storage_);
  }
  T& value() {
    assert(has_value());
    return std::get<0>(storage_);
  }
  const E& error() const {
    assert(!has_value());
    return std::get<1>(storage_);
  }
  const T& operator*() const { return value(); }
  const T* operator->() const { return &value(); }

 private:
  std::variant<T, E> storage_;
};

}  // namespace firetrack
