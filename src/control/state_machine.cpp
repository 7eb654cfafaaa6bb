#include "firetrack/control/state_machine.hpp"

#include <atomic>

#include "firetrack/control/transition_table.hpp"

namespace firetrack::control {
namespace {

std::atomic<std::uint64_t> g_illegal_transitions{0};

}  // namespace

std::uint64_t illegal_transitions_in_process() {
  return g_illegal_transitions.load(std::memory_order_relaxed);
}

bool StateMachine::transition(MissionContext& mission, Next next) {
  ControllerStatus& status = mission.status;
  const SupervisorState from = id();
  const SupervisorState to = id_of(next.to);
  if (!is_legal(from, to, next.reason)) {
    // A mistake in the code, not in the world: no half-made move (neither
    // exit nor enter runs), and the count shows in the BMS status and the
    // live view, and fails the test that caused it.
    ++status.illegal_transitions;
    g_illegal_transitions.fetch_add(1, std::memory_order_relaxed);
    status.last_illegal_transition = std::string(name(from)) + " -> " + std::string(name(to)) +
                                     " (" + std::string(name(next.reason)) + ")";
    return false;
  }
  const hal::Timestamp now = mission.devices.clock.now();
  std::visit([&](auto& state) { state.exit(mission, next.reason, next.detail); }, state_);
  log_.push({now, from, to, next.reason, std::move(next.detail)});
  status.state = to;
  state_ = std::move(next.to);
  std::visit([&](auto& state) { state.enter(mission, now); }, state_);
  return true;
}

void StateMachine::step(MissionContext& mission, const Cycle& cycle) {
  std::optional<Next> next =
      std::visit([&](auto& state) { return state.step(mission, cycle); }, state_);
  if (next) transition(mission, std::move(*next));
}

}  // namespace firetrack::control
