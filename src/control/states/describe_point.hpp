#pragma once
// A ground point as the transition details write it.

#include <Eigen/Core>
#include <sstream>
#include <string>

namespace firetrack::control {

inline std::string describe_point(const Eigen::Vector2d& point_m) {
  std::ostringstream text;
  text.precision(3);
  text << "(" << point_m.x() << ", " << point_m.y() << ") m";
  return text.str();
}

}  // namespace firetrack::control
