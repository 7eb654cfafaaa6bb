#pragma once
// The controller on a simulated world, stepped cycle by cycle: for hil tests
// that act between cycles (a fault struck, a request made) rather than run a
// whole incident through app::run_incident.

#include <functional>
#include <utility>

#include "firetrack/app/config/config.hpp"
#include "firetrack/app/wiring/device_factory.hpp"
#include "firetrack/app/wiring/geometry_model.hpp"
#include "firetrack/control/controller.hpp"
#include "firetrack/sim/scenario.hpp"
#include "firetrack/sim/sim_world.hpp"

namespace firetrack::hil {

class SimBench {
 public:
  SimBench(app::FiretrackConfig config, sim::Scenario scenario)
      : config_(std::move(config)),
        scenario_(std::move(scenario)),
        world_(scenario_, config_.robot, app::sim_wiring(config_.control)),
        model_(config_),
        controller_(config_.control, {model_.localiser, model_.aim_solver, model_.jet},
                    world_.devices()) {}
  SimBench(const SimBench&) = delete;
  SimBench& operator=(const SimBench&) = delete;

  // Steps until `done` holds or `limit_s` of simulated time has passed;
  // `each` sees every cycle. Returns whether `done` held.
  bool step_until(const std::function<bool()>& done, double limit_s,
                  const std::function<void()>& each = {}) {
    const double until_s = world_.now_s() + limit_s;
    while (world_.now_s() < until_s) {
      controller_.step();
      if (each) each();
      if (done()) return true;
    }
    return false;
  }

  app::FiretrackConfig& config() { return config_; }
  const app::FiretrackConfig& config() const { return config_; }
  sim::SimWorld& world() { return world_; }
  control::Controller& controller() { return controller_; }
  const control::Controller& controller() const { return controller_; }

 private:
  app::FiretrackConfig config_;
  sim::Scenario scenario_;
  sim::SimWorld world_;
  app::GeometryModel model_;
  control::Controller controller_;
};

}  // namespace firetrack::hil
