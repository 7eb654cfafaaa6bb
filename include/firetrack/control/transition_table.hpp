#pragma once
// The supervisor's legal transitions, in one table. A transition is legal
// only as a (from, to, reason) row of this table; the supervisor refuses
// anything else, so an illegal transition cannot happen.

#include <array>
#include <span>

#include "firetrack/control/supervisor_state.hpp"

namespace firetrack::control {

struct Transition {
  SupervisorState from;
  SupervisorState to;
  TransitionReason reason;
};

std::span<const Transition> transition_table();
bool is_legal(SupervisorState from, SupervisorState to, TransitionReason reason);

}  // namespace firetrack::control
