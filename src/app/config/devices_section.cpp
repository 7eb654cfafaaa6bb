// The [devices] section: a backend per device class, then each selected
// driver's own table, read by the driver's reader.

#include "firetrack/app/config/devices_section.hpp"

#include "firetrack/config/read_keys.hpp"
#include "firetrack/drivers/cia402/cia402_section.hpp"
#include "firetrack/drivers/gpio/gpio_section.hpp"
#include "firetrack/drivers/modbus/modbus_section.hpp"
#include "firetrack/drivers/v4l2/v4l2_camera_section.hpp"

namespace firetrack::app {
namespace {

using config::Keys;
using config::NumberRange;
using config::TableReader;

// The backends' names as a choice key, from name().
template <typename Backend, std::size_t N>
config::Key<DevicesConfig> backend_key(std::string key, Backend DevicesConfig::*member,
                                       const std::array<Backend, N>& backends, std::string doc) {
  std::vector<std::pair<std::string, Backend>> names;
  for (Backend backend : backends) names.emplace_back(std::string(name(backend)), backend);
  return config::choice(std::move(key), member, std::move(names), std::move(doc));
}

Keys<DevicesConfig> backend_keys() {
  return {
      backend_key("camera", &DevicesConfig::camera,
                  std::array{CameraBackend::sim, CameraBackend::v4l2}, "the camera's backend"),
      backend_key("filter", &DevicesConfig::filter,
                  std::array{FilterBackend::sim, FilterBackend::gpio},
                  "the IR filter switch's backend"),
      backend_key("io", &DevicesConfig::io, std::array{IoBackend::sim, IoBackend::gpio},
                  "the inputs', outputs' and relays' backend"),
      backend_key("axes", &DevicesConfig::axes,
                  std::array{AxesBackend::sim, AxesBackend::cia402, AxesBackend::modbus},
                  "the joints' backend"),
  };
}

Keys<SimDevicesConfig> sim_keys() {
  using Sim = SimDevicesConfig;
  return {
      config::path("scenario", &Sim::scenario,
                   "every class simulated: the scenario whose world they are"),
      config::number("speed", &Sim::speed, NumberRange::between(0.0, 1000.0), "",
                     "the simulated world's seconds per wall-clock second; 0: as fast as it runs"),
      config::number("axis_max_speed_dps", &Sim::axis_max_speed_dps, NumberRange::positive(360.0),
                     "deg/s", "a bench's simulated axes: top speed"),
      config::number("axis_acceleration_dps2", &Sim::axis_acceleration_dps2,
                     NumberRange::positive(10000.0), "deg/s^2", "and acceleration"),
      config::number("filter_travel_s", &Sim::filter_travel_s, NumberRange::positive(10.0), "s",
                     "a bench's simulated filter: time to change position"),
      config::number("pipe_fill_s", &Sim::pipe_fill_s, NumberRange::between(0.0, 60.0), "s",
                     "a bench's flow switch follows its valve after this"),
      config::boolean("alarm_raised", &Sim::alarm_raised, "a bench's fire-alarm input"),
  };
}

// A key of the Modbus rules names its axis by the axis's table path
// ("devices.modbus.elevation"): below [devices], without "devices.".
std::string below_devices(std::string key) {
  const std::string prefix = "devices.";
  if (key.rfind(prefix, 0) == 0) key.erase(0, prefix.size());
  return key;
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

const config::Tables<DevicesConfig>& devices_tables() {
  static const config::Tables<DevicesConfig> tables{
      {"", "docs/hardware.md", backend_keys()},
      config::table<DevicesConfig>("sim", "docs/hardware.md", sim_keys(), &DevicesConfig::sim),
  };
  return tables;
}

std::vector<config::KeyProblem> validate(const DevicesConfig& devices) {
  std::vector<config::KeyProblem> problems = config::check_tables(devices_tables(), devices);
  const auto add = [&problems](std::string key, std::string message) {
    problems.push_back({std::move(key), std::move(message)});
  };
  if (devices.camera == CameraBackend::v4l2 && !devices.v4l2) {
    add("camera", "\"v4l2\" needs a [devices.v4l2] table");
  }
  if ((devices.io == IoBackend::gpio || devices.filter == FilterBackend::gpio) && !devices.gpio) {
    add(devices.io == IoBackend::gpio ? "io" : "filter", "\"gpio\" needs a [devices.gpio] table");
  }
  if (devices.filter == FilterBackend::gpio && devices.gpio && !devices.gpio->filter) {
    add("filter", "\"gpio\" needs a [devices.gpio.filter] table");
  }
  if (devices.filter == FilterBackend::gpio && devices.io != IoBackend::gpio) {
    // The GPIO configuration names the inputs' and outputs' lines too.
    add("filter", "\"gpio\" needs io = \"gpio\" as well");
  }
  if (devices.cia402) {
    const DevicesConfig::Cia402& axes = *devices.cia402;
    if (axes.azimuth.interface == axes.elevation.interface &&
        axes.azimuth.node_id == axes.elevation.node_id) {
      add("cia402.elevation", "node_id " + std::to_string(axes.elevation.node_id) + " on " +
                                  axes.elevation.interface +
                                  " is joint 1's already: each joint needs its own node");
    }
  } else if (devices.axes == AxesBackend::cia402) {
    add("axes", "\"cia402\" needs [devices.cia402.azimuth] and [devices.cia402.elevation]");
  }
  if (devices.modbus) {
    const DevicesConfig::Modbus& modbus = *devices.modbus;
    for (config::KeyProblem& problem :
         drivers::validate_keys(modbus.bus, {modbus.azimuth, modbus.elevation})) {
      add(below_devices(problem.key), std::move(problem.message));
    }
  } else if (devices.axes == AxesBackend::modbus) {
    add("axes", "\"modbus\" needs a [devices.modbus] table");
  }
  if (devices.camera == CameraBackend::sim && !devices.all_simulated()) {
    add("camera",
        "\"sim\" renders the simulated world, which needs every device class simulated "
        "(filter, io and axes \"sim\")");
  }
  if (devices.all_simulated() && !devices.sim.scenario) {
    add("sim", "every device class is simulated: [devices.sim] needs a scenario");
  }
  return problems;
}

DevicesConfig read_devices_section(TableReader& table, const std::filesystem::path& config_folder) {
  DevicesConfig devices;
  config::OpenedTables opened(table);
  config::read_tables(opened, devices_tables(), devices, config_folder);
  // A driver's table is read (and checked) wherever it is written, so that
  // switching a class between "sim" and its driver needs no other edit.
  if (auto v4l2 = table.optional_table("v4l2")) {
    devices.v4l2 = drivers::read_v4l2_camera_section(*v4l2);
  }
  if (auto gpio = table.optional_table("gpio")) devices.gpio = drivers::read_gpio_section(*gpio);
  if (auto cia402 = table.optional_table("cia402")) {
    DevicesConfig::Cia402 read;
    if (auto azimuth = cia402->required_table("azimuth")) {
      read.azimuth = drivers::read_cia402_axis_section(*azimuth);
    }
    if (auto elevation = cia402->required_table("elevation")) {
      read.elevation = drivers::read_cia402_axis_section(*elevation);
    }
    cia402->reject_unknown_keys();
    devices.cia402 = read;
  }
  if (auto modbus = table.optional_table("modbus")) {
    DevicesConfig::Modbus read;
    // The axes' tables first, so that the bus's reader does not take them
    // for unknown keys.
    auto azimuth = modbus->required_table("azimuth");
    auto elevation = modbus->required_table("elevation");
    if (azimuth) read.azimuth = drivers::read_modbus_axis_section(*azimuth);
    if (elevation) read.elevation = drivers::read_modbus_axis_section(*elevation);
    read.bus = drivers::read_modbus_bus_section(*modbus);
    devices.modbus = read;
  }
  opened.reject_unknown_keys();
  table.reject_unknown_keys();
  config::report_problems(table, validate(devices));
  return devices;
}

}  // namespace firetrack::app
