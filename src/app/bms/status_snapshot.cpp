#include "firetrack/app/bms/status_snapshot.hpp"

namespace firetrack::app::bms {

std::uint16_t fault_bit(control::TransitionReason reason) {
  if (!control::is_fault_reason(reason)) return 0;
  int bit = 0;
  for (int index = 0; index < static_cast<int>(reason); ++index) {
    if (control::is_fault_reason(static_cast<control::TransitionReason>(index))) ++bit;
  }
  return static_cast<std::uint16_t>(1U << bit);
}

}  // namespace firetrack::app::bms
