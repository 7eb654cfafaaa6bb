#include "firetrack/app/wiring/geometry_model.hpp"

#include <stdexcept>

#include "firetrack/app/calibration/compensation_messages.hpp"

namespace firetrack::app {
namespace {

// validate() has already refused breakpoints and slopes that cannot make a
// compensation, so a failure here is a caller that skipped it.
geometry::ElevationCompensation build_compensation(const FiretrackConfig& config) {
  auto built = geometry::ElevationCompensation::create(config.compensation_breakpoints_deg,
                                                       config.compensation_slopes);
  if (!built) throw std::invalid_argument("compensation: " + describe(built.error()));
  return built.value();
}

}  // namespace

GeometryModel::GeometryModel(const FiretrackConfig& config)
    : kinematics(config.robot),
      camera(config.camera),
      localiser(kinematics, camera),
      compensation(build_compensation(config)),
      aim_solver(kinematics, compensation, config.limits),
      jet(kinematics, config.jet) {}

}  // namespace firetrack::app
