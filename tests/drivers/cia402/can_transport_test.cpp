// The transport over a socketpair: frames both ways, timeouts, wake-ups,
// malformed reads and a vanished peer; and SocketCAN's error for a
// missing interface.

#include "firetrack/drivers/cia402/can_transport.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include "firetrack/drivers/cia402/socketcan.hpp"

namespace {

using namespace firetrack::drivers;
using namespace std::chrono_literals;
using testing::HasSubstr;

struct Pair {
  CanTransport near{-1};
  int far = -1;
  Pair() {
    int fds[2];
    EXPECT_EQ(::socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0, fds), 0);
    near = CanTransport(fds[0]);
    far = fds[1];
  }
  ~Pair() {
    if (far >= 0) ::close(far);
  }
};

TEST(Cia402CanTransport, CarriesFramesBothWays) {
  Pair pair;
  can_frame sent{};
  sent.can_id = 0x183;
  sent.len = 6;
  sent.data[5] = 0x5A;
  ASSERT_EQ(::write(pair.far, &sent, sizeof sent), static_cast<ssize_t>(sizeof sent));
  can_frame received{};
  ASSERT_EQ(pair.near.receive(received, 5s), ReceiveResult::frame);
  EXPECT_EQ(received.can_id, 0x183u);
  EXPECT_EQ(received.len, 6);
  EXPECT_EQ(received.data[5], 0x5A);

  ASSERT_TRUE(pair.near.send(sent));
  can_frame echoed{};
  ASSERT_EQ(::read(pair.far, &echoed, sizeof echoed), static_cast<ssize_t>(sizeof echoed));
  EXPECT_EQ(echoed.can_id, 0x183u);
}

TEST(Cia402CanTransport, TimesOutWhenNothingArrives) {
  Pair pair;
  can_frame frame{};
  EXPECT_EQ(pair.near.receive(frame, 1ms), ReceiveResult::timeout);
  EXPECT_EQ(pair.near.receive(frame, firetrack::hal::Duration::zero()), ReceiveResult::timeout);
}

TEST(Cia402CanTransport, AWakeBeforeTheWaitIsKeptForIt) {
  Pair pair;
  pair.near.wake();
  can_frame frame{};
  EXPECT_EQ(pair.near.receive(frame, 60s), ReceiveResult::woken);
  EXPECT_EQ(pair.near.receive(frame, 1ms), ReceiveResult::timeout);
}

TEST(Cia402CanTransport, WakeInterruptsAWaitFromAnotherThread) {
  Pair pair;
  // No timing is asserted: the wake is kept until a receive consumes it
  // (the test above), so whether it comes before the receive waits or
  // while it waits, the receive returns woken. The pause only makes the
  // second case, a wait interrupted, the usual one.
  std::thread waker([&] {
    std::this_thread::sleep_for(20ms);
    pair.near.wake();
  });
  can_frame frame{};
  // Far longer than the wake takes, so that only the wake ends it in time.
  EXPECT_EQ(pair.near.receive(frame, 60s), ReceiveResult::woken);
  waker.join();
  // Consumed: the next wait times out.
  EXPECT_EQ(pair.near.receive(frame, 1ms), ReceiveResult::timeout);
}

TEST(Cia402CanTransport, WakeComesBeforeWaitingFrames) {
  Pair pair;
  can_frame frame{};
  ASSERT_EQ(::write(pair.far, &frame, sizeof frame), static_cast<ssize_t>(sizeof frame));
  pair.near.wake();
  EXPECT_EQ(pair.near.receive(frame, 1s), ReceiveResult::woken);
  EXPECT_EQ(pair.near.receive(frame, 1s), ReceiveResult::frame);
}

TEST(Cia402CanTransport, WrongSizedReadsAndOversizedDlcAreMalformed) {
  Pair pair;
  const char garbage[5] = {1, 2, 3, 4, 5};
  ASSERT_EQ(::write(pair.far, garbage, sizeof garbage), 5);
  can_frame frame{};
  EXPECT_EQ(pair.near.receive(frame, 5s), ReceiveResult::malformed);
  EXPECT_THAT(pair.near.error(), HasSubstr("5 bytes"));

  can_frame bad_dlc{};
  bad_dlc.can_id = 0x183;
  bad_dlc.len = 15;
  ASSERT_EQ(::write(pair.far, &bad_dlc, sizeof bad_dlc), static_cast<ssize_t>(sizeof bad_dlc));
  EXPECT_EQ(pair.near.receive(frame, 5s), ReceiveResult::malformed);
  EXPECT_THAT(pair.near.error(), HasSubstr("DLC 15"));

  // Still usable.
  can_frame good{};
  good.len = 1;
  ASSERT_EQ(::write(pair.far, &good, sizeof good), static_cast<ssize_t>(sizeof good));
  EXPECT_EQ(pair.near.receive(frame, 5s), ReceiveResult::frame);
}

TEST(Cia402CanTransport, ClosedPeerFailsReceiveAndSend) {
  Pair pair;
  ::close(pair.far);
  pair.far = -1;
  can_frame frame{};
  EXPECT_EQ(pair.near.receive(frame, 5s), ReceiveResult::failed);
  EXPECT_THAT(pair.near.error(), HasSubstr("closed by its peer"));
  EXPECT_FALSE(pair.near.send(frame));
  EXPECT_FALSE(pair.near.error().empty());
}

TEST(Cia402CanTransport, NoDescriptorFailsCleanly) {
  CanTransport none(-1);
  can_frame frame{};
  EXPECT_EQ(none.receive(frame, 1ms), ReceiveResult::failed);
  EXPECT_FALSE(none.send(frame));
  none.wake();  // harmless
}

TEST(Cia402SocketCan, MissingInterfaceIsAClearError) {
  auto transport = open_socketcan("nosuchcan7", {});
  ASSERT_FALSE(transport);
  EXPECT_THAT(transport.error(), HasSubstr("no network interface 'nosuchcan7'"));
  auto unnamed = open_socketcan("", {});
  ASSERT_FALSE(unnamed);
  EXPECT_THAT(unnamed.error(), HasSubstr("not a valid interface name"));
}

}  // namespace
