#include "geometry_commands.hpp"

#include <cmath>
#include <cstdio>
#include <string>

#include "firetrack/app/wiring/geometry_model.hpp"
#include "firetrack/geometry/angles.hpp"

namespace firetrack::tools {

namespace {

nlohmann::json pair(const Eigen::Vector2d& value) {
  return nlohmann::json::array({value.x(), value.y()});
}

nlohmann::json aim_json(const geometry::AimSolution& aim) {
  nlohmann::json output = {
      {"theta1_deg", aim.theta1_deg},
      {"theta2_deg", aim.line_of_sight_theta2_deg},
      {"compensation_deg", aim.compensation_deg},
      {"command_theta1_deg", aim.command.theta1_deg},
      {"command_theta2_deg", aim.command.theta2_deg},
      {"reachable", aim.reachable()},
  };
  if (aim.failure) output["reason"] = std::string(geometry::describe(*aim.failure));
  return output;
}

}  // namespace

CommandResult project_command(const app::GeometryModel& model, const geometry::JointAngles& joints,
                              const Eigen::Vector2d& ground_m) {
  const auto projection = model.localiser.project({ground_m.x(), ground_m.y(), 0.0}, joints);
  if (!projection) {
    // Behind the camera: there is no pixel to give.
    return {{{"pixel", nullptr}, {"visible", false}}, 0};
  }
  return {{{"pixel", pair(projection->pixel_px)}, {"visible", projection->visible}}, 0};
}

CommandResult locate_command(const app::GeometryModel& model, const geometry::JointAngles& joints,
                             const Eigen::Vector2d& pixel_px) {
  const auto ground = model.localiser.ground_from_pixel(pixel_px, joints);
  if (!ground) {
    return {{{"error", std::string(geometry::describe(ground.error()))}},
            kExitNoGroundIntersection};
  }
  return {{{"ground_m", pair(*ground)}}, 0};
}

CommandResult aim_command(const app::GeometryModel& model, const Eigen::Vector2d& target_m) {
  return {aim_json(model.aim_solver.aim(target_m)), 0};
}

CommandResult layout_command(const app::GeometryModel& model, const LayoutOptions& options) {
  nlohmann::json fires = nlohmann::json::array();
  for (const Eigen::Vector2d& fire : options.fires_m) {
    const double azimuth_deg = geometry::degrees_from_radians(std::atan2(fire.y(), fire.x()));
    const geometry::JointAngles scan_stop{azimuth_deg + options.stop_offset_deg,
                                          options.scan_theta2_deg};
    nlohmann::json entry = {
        {"fire_m", pair(fire)},
        {"range_m", fire.norm()},
        {"scan_stop",
         {{"theta1_deg", scan_stop.theta1_deg}, {"theta2_deg", scan_stop.theta2_deg}}}};
    const auto pixel = model.localiser.pixel_from_ground(fire, scan_stop);
    if (!pixel) {
      entry["visible"] = false;
    } else {
      entry["visible"] = true;
      entry["pixel"] = pair(*pixel);
      const auto located = model.localiser.ground_from_pixel(*pixel, scan_stop);
      if (located) {
        entry["located_m"] = pair(*located);
        entry["localisation_error_m"] = (*located - fire).norm();
      } else {
        entry["locate_error"] = std::string(geometry::describe(located.error()));
      }
    }
    entry["aim"] = aim_json(model.aim_solver.aim(fire, scan_stop.theta1_deg));
    fires.push_back(std::move(entry));
  }
  return {{{"fires", std::move(fires)}}, 0};
}

std::string layout_table(const nlohmann::json& layout) {
  std::string table =
      "fire (x, y) m     range m  seen at pixel (u, v)   localised (x, y) m    error m   "
      "theta1 deg  theta2 deg  delta deg  command theta2 deg\n";
  char line[256];
  for (const auto& fire : layout.at("fires")) {
    const auto& aim = fire.at("aim");
    std::string seen = "not in view";
    std::string located = "-";
    std::string error = "-";
    if (fire.at("visible").get<bool>()) {
      std::snprintf(line, sizeof line, "(%7.1f, %6.1f)", fire["pixel"][0].get<double>(),
                    fire["pixel"][1].get<double>());
      seen = line;
      if (fire.contains("located_m")) {
        std::snprintf(line, sizeof line, "(%8.3f, %8.3f)", fire["located_m"][0].get<double>(),
                      fire["located_m"][1].get<double>());
        located = line;
        std::snprintf(line, sizeof line, "%.1e", fire["localisation_error_m"].get<double>());
        error = line;
      }
    }
    std::snprintf(line, sizeof line,
                  "(%6.1f, %6.1f)  %7.2f  %-21s  %-20s  %-8s  %10.2f  %10.2f  %9.2f  %18.2f%s\n",
                  fire["fire_m"][0].get<double>(), fire["fire_m"][1].get<double>(),
                  fire["range_m"].get<double>(), seen.c_str(), located.c_str(), error.c_str(),
                  aim["theta1_deg"].get<double>(), aim["theta2_deg"].get<double>(),
                  aim["compensation_deg"].get<double>(), aim["command_theta2_deg"].get<double>(),
                  aim["reachable"].get<bool>() ? "" : "  (unreachable)");
    table += line;
  }
  return table;
}

}  // namespace firetrack::tools
