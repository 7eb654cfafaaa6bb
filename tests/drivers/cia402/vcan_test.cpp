// On a real SocketCAN bus: the virtual one, vcan0, where it exists (set up
// with `ip link add dev vcan0 type vcan && ip link set up vcan0`). The
// simulated drives sit on their own raw sockets on the same bus; two axes
// share it, each on its own filtered socket.

#include <gtest/gtest.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cmath>
#include <memory>

#include "firetrack/drivers/cia402/canopen.hpp"
#include "firetrack/drivers/cia402/cia402_axis.hpp"
#include "firetrack/hal/monotonic_clock.hpp"
#include "sim_drive.hpp"
#include "wait_for.hpp"

namespace firetrack::drivers::cia402_sim {
namespace {

constexpr const char* kBus = "vcan0";

// A raw socket on the bus for a simulated drive, receiving what a drive hears.
int drive_socket(std::uint8_t node_id) {
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) return -1;
  const canid_t mask = CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG;
  const can_filter filters[] = {{canopen::kNmtCobId, mask},
                                {canopen::rpdo1_cob_id(node_id), mask},
                                {canopen::sdo_request_cob_id(node_id), mask}};
  ::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, filters, sizeof filters);
  sockaddr_can address{};
  address.can_family = AF_CAN;
  address.can_ifindex = static_cast<int>(::if_nametoindex(kBus));
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address) < 0) {
    ::close(fd);
    return -1;
  }
  return fd;
}

Cia402AxisConfig bus_config(int node_id) {
  Cia402AxisConfig config;
  config.interface = kBus;
  config.node_id = node_id;
  config.counts_per_deg = 1000.0;
  config.max_speed_dps = 90.0;
  config.acceleration_dps2 = 900.0;
  config.deceleration_dps2 = 900.0;
  config.quick_stop_deceleration_dps2 = 1800.0;
  config.position_tolerance_deg = 0.02;
  config.heartbeat_period_ms = 50;
  config.heartbeat_timeout_factor = 20.0;
  config.sdo_timeout_ms = 500;
  config.state_transition_timeout_ms = 2000;
  config.cycle_period_ms = 5;
  return config;
}

class Cia402VcanTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (::if_nametoindex(kBus) == 0) {
      GTEST_SKIP() << "no " << kBus << " on this machine (ip link add dev vcan0 type vcan; "
                   << "ip link set up vcan0)";
    }
  }
  std::unique_ptr<SimDrive> start_drive(std::uint8_t node_id) {
    const int fd = drive_socket(node_id);
    EXPECT_GE(fd, 0) << "cannot open a raw CAN socket on " << kBus;
    if (fd < 0) return nullptr;
    SimDriveOptions options;
    options.node_id = node_id;
    return std::make_unique<SimDrive>(fd, options);
  }
  const hal::MonotonicClock clock_;
  static bool settled_at(const Cia402Axis& axis, double position_deg) {
    return wait_for([&] {
      const auto status = axis.status();
      return status.settled && std::abs(status.position_deg - position_deg) <= 0.02;
    });
  }
};

TEST_F(Cia402VcanTest, AxisMovesADriveOnTheBus) {
  auto drive = start_drive(3);
  ASSERT_TRUE(drive);
  auto axis = open_cia402_axis(bus_config(3), clock_);
  ASSERT_TRUE(axis) << axis.error();
  Cia402Axis& joint = *axis.value();
  joint.enable();
  ASSERT_TRUE(wait_for([&] { return joint.status().enabled; })) << joint.status().fault_detail;
  EXPECT_EQ(joint.diagnostics().device_name, "firetrack simulated CiA 402 servo drive");
  joint.move_to(10.0, 45.0);
  EXPECT_TRUE(settled_at(joint, 10.0));
  axis.value().reset();  // before the drive
}

TEST_F(Cia402VcanTest, TwoAxesShareTheBus) {
  auto drive_a = start_drive(3);
  auto drive_b = start_drive(4);
  ASSERT_TRUE(drive_a && drive_b);
  auto axis_a = open_cia402_axis(bus_config(3), clock_);
  auto axis_b = open_cia402_axis(bus_config(4), clock_);
  ASSERT_TRUE(axis_a && axis_b);
  Cia402Axis& a = *axis_a.value();
  Cia402Axis& b = *axis_b.value();
  a.enable();
  b.enable();
  ASSERT_TRUE(wait_for([&] { return a.status().enabled && b.status().enabled; }));
  a.move_to(-5.0, 45.0);
  b.move_to(7.5, 45.0);
  EXPECT_TRUE(settled_at(a, -5.0));
  EXPECT_TRUE(settled_at(b, 7.5));
  EXPECT_EQ(drive_a->state().target_counts, -5000);
  EXPECT_EQ(drive_b->state().target_counts, 7500);
  axis_a.value().reset();
  axis_b.value().reset();
}

}  // namespace
}  // namespace firetrack::drivers::cia402_sim
