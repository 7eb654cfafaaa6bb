#include "firetrack/control/test_shots.hpp"

namespace firetrack::control {

std::string_view name(TestShotPhase phase) {
  switch (phase) {
    case TestShotPhase::none:
      return "none";
    case TestShotPhase::running:
      return "running";
    case TestShotPhase::complete:
      return "complete";
    case TestShotPhase::aborted:
      return "aborted";
  }
  return "unknown";
}

}  // namespace firetrack::control
