#pragma once
// A simulated GPIO chip from the kernel's gpio-sim (configfs), for the
// hardware tests: real /dev/gpiochipN lines whose inputs the test pulls up
// or down through sysfs and whose outputs it reads back. Needs root, the
// gpio-sim module and configfs at /sys/kernel/config.

#include <memory>
#include <string>
#include <vector>

namespace firetrack::drivers::testing {

class GpioSimChip {
 public:
  // The chip with these line names (index = offset), or empty with the
  // reason in `skip_reason` where gpio-sim cannot be used here. Any other
  // failure (gpio-sim present but misbehaving) is in `error`.
  static std::unique_ptr<GpioSimChip> create(const std::vector<std::string>& line_names,
                                             std::string& skip_reason, std::string& error);
  ~GpioSimChip();
  GpioSimChip(const GpioSimChip&) = delete;
  GpioSimChip& operator=(const GpioSimChip&) = delete;

  // "gpiochipN", as libgpiod finds it.
  const std::string& chip_name() const { return chip_name_; }
  // The outside world drives an input line.
  bool set_pull(unsigned int offset, bool high) const;
  // The level the line presents (what an output drives).
  bool value(unsigned int offset) const;

 private:
  GpioSimChip(std::string device_dir, std::size_t line_count);
  std::string line_attribute(unsigned int offset, const std::string& attribute) const;

  std::string device_dir_;
  std::size_t line_count_;
  std::string chip_name_;
  std::string device_name_;
};

}  // namespace firetrack::drivers::testing
