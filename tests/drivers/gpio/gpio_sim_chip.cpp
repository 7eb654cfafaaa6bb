#include "gpio_sim_chip.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>

#include "test_support.hpp"

namespace firetrack::drivers::testing {

namespace {

const std::string kConfigfs = "/sys/kernel/config/gpio-sim";
const std::string kPlatformDevices = "/sys/devices/platform";

std::optional<std::string> write_file(const std::string& path, const std::string& text) {
  const int fd = ::open(path.c_str(), O_WRONLY);
  if (fd < 0) return path + ": " + std::strerror(errno);
  const ssize_t written = ::write(fd, text.data(), text.size());
  const int write_errno = errno;
  ::close(fd);
  if (written != static_cast<ssize_t>(text.size())) return path + ": " + std::strerror(write_errno);
  return std::nullopt;
}

std::string read_file(const std::string& path) {
  std::ifstream file(path);
  std::string text;
  std::getline(file, text);
  return text;
}

}  // namespace

GpioSimChip::GpioSimChip(std::string device_dir, std::size_t line_count)
    : device_dir_(std::move(device_dir)), line_count_(line_count) {}

std::unique_ptr<GpioSimChip> GpioSimChip::create(const std::vector<std::string>& line_names,
                                                 std::string& skip_reason, std::string& error) {
  if (!std::filesystem::is_directory(kConfigfs)) {
    skip_reason = "gpio-sim is not available: " + kConfigfs +
                  " is missing (needs root, 'modprobe gpio-sim' and configfs mounted at "
                  "/sys/kernel/config)";
    return nullptr;
  }
  const std::string device_dir = kConfigfs + "/firetrack-test-" + std::to_string(::getpid());
  if (::mkdir(device_dir.c_str(), 0755) != 0) {
    skip_reason = "cannot create a gpio-sim chip in " + kConfigfs + ": " + std::strerror(errno) +
                  " (needs root)";
    return nullptr;
  }
  std::unique_ptr<GpioSimChip> chip(new GpioSimChip(device_dir, line_names.size()));
  const std::string bank = device_dir + "/bank0";
  if (::mkdir(bank.c_str(), 0755) != 0) {
    error = bank + ": " + std::strerror(errno);
    return nullptr;
  }
  if (auto failed = write_file(bank + "/num_lines", std::to_string(line_names.size()))) {
    error = *failed;
    return nullptr;
  }
  for (std::size_t offset = 0; offset < line_names.size(); ++offset) {
    const std::string line_dir = bank + "/line" + std::to_string(offset);
    if (::mkdir(line_dir.c_str(), 0755) != 0) {
      error = line_dir + ": " + std::strerror(errno);
      return nullptr;
    }
    if (auto failed = write_file(line_dir + "/name", line_names[offset])) {
      error = *failed;
      return nullptr;
    }
  }
  if (auto failed = write_file(device_dir + "/live", "1")) {
    error = *failed;
    return nullptr;
  }
  chip->chip_name_ = read_file(bank + "/chip_name");
  chip->device_name_ = read_file(device_dir + "/dev_name");
  const std::string device_node = "/dev/" + chip->chip_name_;
  if (chip->chip_name_.empty() ||
      !eventually([&] { return std::filesystem::exists(device_node); })) {
    error = "the gpio-sim chip went live but " + device_node + " did not appear";
    return nullptr;
  }
  return chip;
}

GpioSimChip::~GpioSimChip() {
  (void)write_file(device_dir_ + "/live", "0");
  const std::string bank = device_dir_ + "/bank0";
  for (std::size_t offset = 0; offset < line_count_; ++offset) {
    (void)::rmdir((bank + "/line" + std::to_string(offset)).c_str());
  }
  (void)::rmdir(bank.c_str());
  (void)::rmdir(device_dir_.c_str());
}

std::string GpioSimChip::line_attribute(unsigned int offset, const std::string& attribute) const {
  return kPlatformDevices + "/" + device_name_ + "/" + chip_name_ + "/sim_gpio" +
         std::to_string(offset) + "/" + attribute;
}

bool GpioSimChip::set_pull(unsigned int offset, bool high) const {
  return !write_file(line_attribute(offset, "pull"), high ? "pull-up" : "pull-down");
}

bool GpioSimChip::value(unsigned int offset) const {
  return read_file(line_attribute(offset, "value")) == "1";
}

}  // namespace firetrack::drivers::testing
