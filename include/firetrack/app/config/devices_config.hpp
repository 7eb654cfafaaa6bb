#pragma once
// Which backend drives each device class (the [devices] section), and each
// driver's settings. "sim" everywhere is the simulated world of a scenario;
// "sim" beside real drivers is a bench part that runs by itself (see
// sim/bench_devices.hpp). docs/hardware.md documents every key.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "firetrack/drivers/cia402/cia402_config.hpp"
#include "firetrack/drivers/gpio/gpio_config.hpp"
#include "firetrack/drivers/modbus/modbus_config.hpp"
#include "firetrack/drivers/v4l2/v4l2_camera_config.hpp"

namespace firetrack::app {

enum class CameraBackend { sim, v4l2 };
enum class FilterBackend { sim, gpio };
enum class IoBackend { sim, gpio };  // inputs, outputs and relays
enum class AxesBackend { sim, cia402, modbus };

std::string_view name(CameraBackend backend);
std::string_view name(FilterBackend backend);
std::string_view name(IoBackend backend);
std::string_view name(AxesBackend backend);

// [devices.sim]: the simulated parts.
struct SimDevicesConfig {
  // Every class simulated: the scenario whose world they belong to
  // (relative paths from the configuration file's folder).
  std::optional<std::filesystem::path> scenario;
  // The daemon on that world: simulated seconds per wall-clock second
  // (1: real time, for a BMS or a person to watch); 0: as fast as it runs.
  double speed = 1.0;
  // A bench's simulated parts beside real ones.
  double axis_max_speed_dps = 30.0;
  double axis_acceleration_dps2 = 60.0;
  double filter_travel_s = 0.3;
  double pipe_fill_s = 0.5;   // the bench's flow switch follows its valve after this
  bool alarm_raised = false;  // the bench's fire-alarm input
};

struct DevicesConfig {
  CameraBackend camera = CameraBackend::sim;
  FilterBackend filter = FilterBackend::sim;
  IoBackend io = IoBackend::sim;
  AxesBackend axes = AxesBackend::sim;
  std::optional<drivers::V4l2CameraConfig> v4l2;  // [devices.v4l2]
  std::optional<drivers::GpioConfig> gpio;        // [devices.gpio]
  // [devices.modbus] (the bus both drives share), with
  // [devices.modbus.azimuth] and [devices.modbus.elevation].
  struct Modbus {
    drivers::ModbusBusConfig bus;
    drivers::ModbusAxisConfig azimuth;
    drivers::ModbusAxisConfig elevation;
  };
  std::optional<Modbus> modbus;
  // [devices.cia402.azimuth] and [devices.cia402.elevation]: one CANopen
  // node each.
  struct Cia402 {
    drivers::Cia402AxisConfig azimuth;
    drivers::Cia402AxisConfig elevation;
  };
  std::optional<Cia402> cia402;
  SimDevicesConfig sim;

  bool all_simulated() const {
    return camera == CameraBackend::sim && filter == FilterBackend::sim && io == IoBackend::sim &&
           axes == AxesBackend::sim;
  }
};

}  // namespace firetrack::app
