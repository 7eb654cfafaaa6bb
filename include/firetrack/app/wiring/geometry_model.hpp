#pragma once
// The geometry objects a validated configuration describes, built once so
// that the daemon, the simulator's harness and the tools compute with the
// same chain.

#include "firetrack/app/config/config.hpp"
#include "firetrack/geometry/aim_solver.hpp"
#include "firetrack/geometry/ballistics.hpp"
#include "firetrack/geometry/camera_model.hpp"
#include "firetrack/geometry/compensation.hpp"
#include "firetrack/geometry/kinematics.hpp"
#include "firetrack/geometry/localisation.hpp"

namespace firetrack::app {

struct GeometryModel {
  explicit GeometryModel(const FiretrackConfig& config);

  geometry::RobotKinematics kinematics;
  geometry::CameraModel camera;
  geometry::GroundLocaliser localiser;
  geometry::ElevationCompensation compensation;
  geometry::AimSolver aim_solver;
  geometry::JetBallistics jet;
};

}  // namespace firetrack::app
