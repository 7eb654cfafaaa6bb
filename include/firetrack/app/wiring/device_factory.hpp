#pragma once
// The one place that builds real or simulated devices, per device class,
// from the configuration's [devices] section: the control code then sees
// only hal::Devices, whatever is behind them.

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "firetrack/app/config/config.hpp"
#include "firetrack/drivers/gpio/line_provider.hpp"
#include "firetrack/drivers/v4l2/v4l2_syscalls.hpp"
#include "firetrack/hal/devices.hpp"

namespace firetrack::sim {
class SimWorld;
struct Scenario;
struct SimWiring;
}  // namespace firetrack::sim

namespace firetrack::app {

// Every device that could not be opened, each naming the device and why.
class DeviceError : public std::runtime_error {
 public:
  explicit DeviceError(std::vector<std::string> problems);
  const std::vector<std::string>& problems() const { return problems_; }

 private:
  std::vector<std::string> problems_;
};

// The simulated world's lines wired as the controller's configuration says.
sim::SimWiring sim_wiring(const control::ControlConfig& control);

// Where the drivers meet the kernel; the tests substitute fakes.
struct DriverSeams {
  drivers::V4l2Syscalls* v4l2 = nullptr;        // null: the real system calls
  std::shared_ptr<drivers::LineProvider> gpio;  // null: libgpiod
};

class DeviceSet {
 public:
  // Opens every device; throws DeviceError where any fails (all are tried)
  // or where the configuration has no [devices] section, and
  // config::ConfigError where the simulated world's scenario is bad.
  explicit DeviceSet(const FiretrackConfig& config, const DriverSeams& seams = {});
  // With every class simulated, the world of `scenario` (the tools and the
  // tests pass one in rather than name a file).
  DeviceSet(const FiretrackConfig& config, const sim::Scenario& scenario);
  ~DeviceSet();
  DeviceSet(const DeviceSet&) = delete;
  DeviceSet& operator=(const DeviceSet&) = delete;

  hal::Devices& devices();
  // Every class simulated: their world (its camera's wait advances it).
  sim::SimWorld* world();
  // One line per device class, for the log: "camera: v4l2 /dev/video0", ...
  const std::vector<std::string>& description() const;

  struct Parts;

 private:
  std::unique_ptr<Parts> parts_;
};

}  // namespace firetrack::app
