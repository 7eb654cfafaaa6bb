#pragma once
// A filter switch whose status the test sets by hand.

#include "firetrack/hal/filter_switch.hpp"

namespace firetrack::drivers::testing {

class FakeFilterSwitch final : public hal::FilterSwitch {
 public:
  explicit FakeFilterSwitch(hal::FilterPosition position = hal::FilterPosition::ir_in) {
    status_.position = position;
    status_.requested = position;
  }

  void request(hal::FilterPosition position) override {
    status_.requested = position;
    status_.position = hal::FilterPosition::moving;
  }
  hal::FilterStatus status() const override { return status_; }

  // The move asked for last has finished.
  void arrive() { status_.position = status_.requested; }

 private:
  hal::FilterStatus status_;
};

}  // namespace firetrack::drivers::testing
