#pragma once
// The current state and the one door between states: a transition a state
// (or the cycle's fault supervision) asks for is carried out only where the
// table (transition_table.hpp) has its (from, to, reason) row: the old
// state's exit(), the record, the new state's enter(). Anything else is
// refused: the state stays, and the refusal is counted in the status with
// what was asked, never silent.

#include <cstdint>
#include <optional>

#include "firetrack/control/mission.hpp"
#include "firetrack/control/states.hpp"
#include "firetrack/control/transition_log.hpp"

namespace firetrack::control {

// Every refusal in this process, by every state machine: for tests that
// must fail whenever any controller they drive refused a transition.
std::uint64_t illegal_transitions_in_process();

class StateMachine {
 public:
  StateMachine() : state_(IdleState()) {}

  // True where the transition was carried out.
  bool transition(MissionContext& mission, Next next);
  // The current state's step for this cycle; what it asks for goes
  // through transition().
  void step(MissionContext& mission, const Cycle& cycle);

  SupervisorState id() const { return id_of(state_); }
  const State& state() const { return state_; }
  const TransitionLog& log() const { return log_; }

 private:
  State state_;
  TransitionLog log_;
};

}  // namespace firetrack::control
