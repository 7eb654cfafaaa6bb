// The [devices] section: a backend per device class, then each selected
// driver's own table, read by the driver's reader.

#include <array>

#include "firetrack/app/devices_config.hpp"

namespace firetrack::app {
namespace {

using config::NumberRange;
using config::TableReader;

template <typename Backend, std::size_t N>
Backend read_backend(TableReader& table, std::string_view key,
                     const std::array<Backend, N>& backends) {
  std::vector<std::string> allowed;
  for (Backend backend : backends) allowed.emplace_back(name(backend));
  const std::string chosen = table.choice_or(key, allowed.front(), allowed);
  for (Backend backend : backends) {
    if (name(backend) == chosen) return backend;
  }
  return backends.front();
}

void read_sim(TableReader& table, SimDevicesConfig& sim, const std::filesystem::path& folder) {
  if (table.has("scenario")) {
    const std::filesystem::path scenario = table.required_string("scenario");
    sim.scenario = scenario.is_absolute() ? scenario : folder / scenario;
  }
  sim.speed = table.number_or("speed", sim.speed, config::NumberRange::between(0.0, 1000.0));
  sim.axis_max_speed_dps =
      table.number_or("axis_max_speed_dps", sim.axis_max_speed_dps, NumberRange::positive(360.0));
  sim.axis_acceleration_dps2 = table.number_or("axis_acceleration_dps2", sim.axis_acceleration_dps2,
                                               NumberRange::positive(10000.0));
  sim.filter_travel_s =
      table.number_or("filter_travel_s", sim.filter_travel_s, NumberRange::positive(10.0));
  sim.pipe_fill_s =
      table.number_or("pipe_fill_s", sim.pipe_fill_s, NumberRange::between(0.0, 60.0));
  sim.alarm_raised = table.boolean_or("alarm_raised", sim.alarm_raised);
  table.reject_unknown_keys();
}

}  // namespace

std::string_view name(CameraBackend backend) {
  return backend == CameraBackend::v4l2 ? "v4l2" : "sim";
}
std::string_view name(FilterBackend backend) {
  return backend == FilterBackend::gpio ? "gpio" : "sim";
}
std::string_view name(IoBackend backend) { return backend == IoBackend::gpio ? "gpio" : "sim"; }
std::string_view name(AxesBackend backend) {
  switch (backend) {
    case AxesBackend::cia402:
      return "cia402";
    case AxesBackend::modbus:
      return "modbus";
    default:
      return "sim";
  }
}

DevicesConfig read_devices(TableReader& table, const std::filesystem::path& config_folder) {
  DevicesConfig devices;
  devices.camera =
      read_backend(table, "camera", std::array{CameraBackend::sim, CameraBackend::v4l2});
  devices.filter =
      read_backend(table, "filter", std::array{FilterBackend::sim, FilterBackend::gpio});
  devices.io = read_backend(table, "io", std::array{IoBackend::sim, IoBackend::gpio});
  devices.axes = read_backend(
      table, "axes", std::array{AxesBackend::sim, AxesBackend::cia402, AxesBackend::modbus});

  // A driver's table is read (and checked) wherever it is written, so that
  // switching a class between "sim" and its driver needs no other edit.
  if (auto v4l2 = table.optional_table("v4l2")) {
    devices.v4l2 = drivers::read_v4l2_camera_config(*v4l2);
  } else if (devices.camera == CameraBackend::v4l2) {
    table.report("camera", "\"v4l2\" needs a [devices.v4l2] table");
  }
  if (auto gpio = table.optional_table("gpio")) {
    devices.gpio = drivers::read_gpio_config(*gpio);
  } else if (devices.io == IoBackend::gpio || devices.filter == FilterBackend::gpio) {
    table.report(devices.io == IoBackend::gpio ? "io" : "filter",
                 "\"gpio\" needs a [devices.gpio] table");
  }
  if (devices.filter == FilterBackend::gpio && devices.gpio && !devices.gpio->filter) {
    table.report("filter", "\"gpio\" needs a [devices.gpio.filter] table");
  }
  if (devices.filter == FilterBackend::gpio && devices.io != IoBackend::gpio) {
    // The GPIO configuration names the inputs' and outputs' lines too.
    table.report("filter", "\"gpio\" needs io = \"gpio\" as well");
  }
  if (auto cia402 = table.optional_table("cia402")) {
    DevicesConfig::Cia402 read;
    if (auto azimuth = cia402->required_table("azimuth")) {
      read.azimuth = drivers::read_cia402_axis_config(*azimuth);
    }
    if (auto elevation = cia402->required_table("elevation")) {
      read.elevation = drivers::read_cia402_axis_config(*elevation);
    }
    if (read.azimuth.interface == read.elevation.interface &&
        read.azimuth.node_id == read.elevation.node_id) {
      cia402->report("elevation", "node_id " + std::to_string(read.elevation.node_id) + " on " +
                                      read.elevation.interface +
                                      " is joint 1's already: each joint needs its own node");
    }
    cia402->reject_unknown_keys();
    devices.cia402 = read;
  } else if (devices.axes == AxesBackend::cia402) {
    table.report("axes",
                 "\"cia402\" needs [devices.cia402.azimuth] and [devices.cia402.elevation]");
  }
  if (auto modbus = table.optional_table("modbus")) {
    DevicesConfig::Modbus read;
    // The axes' tables first, so that the bus's reader does not take them
    // for unknown keys.
    auto azimuth = modbus->required_table("azimuth");
    auto elevation = modbus->required_table("elevation");
    if (azimuth) read.azimuth = drivers::read_modbus_axis_config(*azimuth);
    if (elevation) read.elevation = drivers::read_modbus_axis_config(*elevation);
    read.bus = drivers::read_modbus_bus_config(*modbus);
    for (const std::string& problem : drivers::validate(read.bus, {read.azimuth, read.elevation})) {
      modbus->report("", problem);
    }
    devices.modbus = read;
  } else if (devices.axes == AxesBackend::modbus) {
    table.report("axes", "\"modbus\" needs a [devices.modbus] table");
  }
  if (auto sim = table.optional_table("sim")) read_sim(*sim, devices.sim, config_folder);
  if (devices.camera == CameraBackend::sim && !devices.all_simulated()) {
    table.report("camera",
                 "\"sim\" renders the simulated world, which needs every device class simulated "
                 "(filter, io and axes \"sim\")");
  }
  if (devices.all_simulated() && !devices.sim.scenario) {
    table.report("sim", "every device class is simulated: [devices.sim] needs a scenario");
  }
  table.reject_unknown_keys();
  return devices;
}

}  // namespace firetrack::app
