// The SDO client against the simulated drive's server (expedited and
// segmented, both ways; aborts; silence), and against a scripted peer for
// answers no sane server gives (wrong toggle, short frames, late answers).

#include "firetrack/drivers/cia402/sdo_client.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <functional>
#include <memory>
#include <thread>

#include "firetrack/drivers/cia402/canopen.hpp"
#include "sim_drive.hpp"
#include "test_clocks.hpp"

namespace {

using namespace firetrack::drivers;
using namespace std::chrono_literals;
using canopen::SdoClient;
using canopen::SdoError;
using firetrack::testing_support::SkipAheadClock;
using testing::HasSubstr;

constexpr std::uint8_t kNode = 3;

// While a transfer waits for an answer that never comes: skips the client's
// clock ahead and wakes its wait every millisecond, so that the timeout
// passes in a few milliseconds instead of its whole length.
class RunAhead {
 public:
  RunAhead(SkipAheadClock& clock, CanTransport& transport)
      : thread_([this, &clock, &transport] {
          while (!stop_) {
            clock.skip(50ms);
            transport.wake();
            std::this_thread::sleep_for(1ms);
          }
        }) {}
  ~RunAhead() {
    stop_ = true;
    thread_.join();
  }
  RunAhead(const RunAhead&) = delete;
  RunAhead& operator=(const RunAhead&) = delete;

 private:
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

std::pair<int, int> socket_pair() {
  int fds[2];
  EXPECT_EQ(::socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0, fds), 0);
  return {fds[0], fds[1]};
}

class Cia402SdoWithDrive : public ::testing::Test {
 protected:
  void start(cia402_sim::SimDriveOptions options = {}) {
    auto [near, far] = socket_pair();
    options.node_id = kNode;
    drive = std::make_unique<cia402_sim::SimDrive>(far, options);
    transport = std::make_unique<CanTransport>(near);
    client = std::make_unique<SdoClient>(*transport, kNode, 500ms, clock,
                                         [this](const can_frame&) { ++other_frames; });
  }
  void TearDown() override {
    client.reset();
    transport.reset();
    drive.reset();
  }

  SkipAheadClock clock;
  std::unique_ptr<cia402_sim::SimDrive> drive;
  std::unique_ptr<CanTransport> transport;
  std::unique_ptr<SdoClient> client;
  int other_frames = 0;
};

TEST_F(Cia402SdoWithDrive, ExpeditedUploadReadsIntegers) {
  start();
  auto device_type = client->read<std::uint32_t>(0x1000, 0);
  ASSERT_TRUE(device_type) << device_type.error().message;
  EXPECT_EQ(device_type.value(), 0x00020192u);
  auto window = client->read<std::uint32_t>(0x6067, 0);
  ASSERT_TRUE(window);
  EXPECT_EQ(window.value(), 10u);
}

TEST_F(Cia402SdoWithDrive, ExpeditedDownloadWritesEverySize) {
  start();
  ASSERT_FALSE(client->write<std::int8_t>(0x6060, 0, 1));
  ASSERT_FALSE(client->write<std::uint16_t>(0x6068, 0, 0xBEEF));
  ASSERT_FALSE(client->write<std::int32_t>(0x607A, 0, -123456));
  EXPECT_EQ(drive->object<std::int8_t>(0x6061, 0), 1);
  EXPECT_EQ(drive->object<std::uint16_t>(0x6068, 0), 0xBEEF);
  EXPECT_EQ(drive->object<std::int32_t>(0x607A, 0), -123456);
  auto back = client->read<std::int32_t>(0x607A, 0);
  ASSERT_TRUE(back);
  EXPECT_EQ(back.value(), -123456);
}

TEST_F(Cia402SdoWithDrive, SegmentedUploadReadsTheDeviceName) {
  // 14 characters: exactly two full segments, the edge of the last-segment flag.
  for (const std::string name :
       {"servo 1", "fourteen chars", "a much longer device name, 41 characters"}) {
    cia402_sim::SimDriveOptions options;
    options.device_name = name;
    start(options);
    auto read = client->read_string(0x1008, 0);
    ASSERT_TRUE(read) << read.error().message;
    EXPECT_EQ(read.value(), name);
    TearDown();
  }
}

TEST_F(Cia402SdoWithDrive, SegmentedDownloadWritesAString) {
  start();
  const std::string text = "written in segments of seven bytes each, and a short one";
  const std::vector<std::uint8_t> bytes(text.begin(), text.end());
  ASSERT_FALSE(client->download(0x2000, 0, bytes));
  auto back = client->read_string(0x2000, 0);
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_EQ(back.value(), text);
}

TEST_F(Cia402SdoWithDrive, AbortsAreDecoded) {
  start();
  auto missing = client->read<std::uint32_t>(0x5FFF, 0);
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().kind, SdoError::Kind::aborted);
  EXPECT_EQ(missing.error().abort_code, 0x06020000u);
  EXPECT_THAT(missing.error().message, HasSubstr("SDO upload of 0x5FFF:00 from node 3"));
  EXPECT_THAT(missing.error().message,
              HasSubstr("0x06020000 (object does not exist in the object dictionary)"));

  auto read_only = client->write<std::uint32_t>(0x1000, 0, 1);
  ASSERT_TRUE(read_only);
  EXPECT_EQ(read_only->abort_code, 0x06010002u);
  EXPECT_THAT(read_only->message, HasSubstr("download of 0x1000:00 to node 3"));
  EXPECT_THAT(read_only->message, HasSubstr("attempt to write a read-only object"));

  auto wrong_size = client->write<std::uint16_t>(0x6081, 0, 1);
  ASSERT_TRUE(wrong_size);
  EXPECT_EQ(wrong_size->abort_code, 0x06070013u);

  drive->abort_sdo_on(0x6083, 0x08000022);
  auto refused = client->write<std::uint32_t>(0x6083, 0, 1000);
  ASSERT_TRUE(refused);
  EXPECT_THAT(refused->message, HasSubstr("present device state"));
}

TEST_F(Cia402SdoWithDrive, TypedReadOfTheWrongSizeIsAProtocolError) {
  start();
  auto wrong = client->read<std::uint16_t>(0x1008, 0);
  ASSERT_FALSE(wrong);
  EXPECT_EQ(wrong.error().kind, SdoError::Kind::protocol);
  EXPECT_THAT(wrong.error().message, HasSubstr("where 2 were expected"));
}

TEST_F(Cia402SdoWithDrive, SilenceIsATimeoutAndTheNextTransferWorks) {
  start();
  drive->set_silent(true);
  auto result = [&] {
    const RunAhead ahead(clock, *transport);
    return client->read<std::uint32_t>(0x1000, 0);
  }();
  ASSERT_FALSE(result);
  EXPECT_EQ(result.error().kind, SdoError::Kind::timeout);
  EXPECT_THAT(result.error().message, HasSubstr("SDO upload of 0x1000:00 from node 3"));
  EXPECT_THAT(result.error().message, HasSubstr("no answer within 500 ms"));
  drive->set_silent(false);
  EXPECT_TRUE(client->read<std::uint32_t>(0x1000, 0));
}

TEST_F(Cia402SdoWithDrive, OtherFramesAreHandedOnWhileWaiting) {
  start();
  ASSERT_FALSE(client->write<std::uint16_t>(0x1017, 0, 5));  // heartbeat every 5 ms
  client->pump(100ms);
  EXPECT_GT(other_frames, 0);
}

// A peer that answers every request with the next scripted answer.
class Cia402SdoWithScript : public ::testing::Test {
 protected:
  using Answer = std::function<std::vector<can_frame>(const can_frame& request)>;

  void start(Answer answer) {
    auto [near, far] = socket_pair();
    peer_fd = far;
    transport = std::make_unique<CanTransport>(near);
    client = std::make_unique<SdoClient>(*transport, kNode, 300ms, clock, nullptr);
    peer = std::thread([this, answer] {
      can_frame request{};
      while (::read(peer_fd, &request, sizeof request) == sizeof request) {
        requests.push_back(request);
        for (const can_frame& frame : answer(request)) {
          [[maybe_unused]] auto sent = ::write(peer_fd, &frame, sizeof frame);
        }
      }
    });
  }
  void TearDown() override {
    client.reset();
    transport.reset();  // closes the near end: the peer's read ends
    if (peer.joinable()) peer.join();
    if (peer_fd >= 0) ::close(peer_fd);
    peer_fd = -1;
  }

  static can_frame answer(std::initializer_list<std::uint8_t> bytes, std::uint8_t len = 8) {
    can_frame frame{};
    frame.can_id = canopen::sdo_response_cob_id(kNode);
    frame.len = len;
    std::size_t at = 0;
    for (std::uint8_t byte : bytes) frame.data[at++] = byte;
    return frame;
  }

  SkipAheadClock clock;
  int peer_fd = -1;
  std::unique_ptr<CanTransport> transport;
  std::unique_ptr<SdoClient> client;
  std::thread peer;
  std::vector<can_frame> requests;  // read after TearDown's join only
};

TEST_F(Cia402SdoWithScript, WrongToggleIsAProtocolErrorAndAborted) {
  start([](const can_frame& request) -> std::vector<can_frame> {
    if (request.data[0] == 0x40) return {answer({0x41, 0x08, 0x10, 0x00, 20, 0, 0, 0})};
    // Every segment with toggle 0: the second one is wrong.
    if ((request.data[0] & 0xE0) == 0x60)
      return {answer({0x00, 'a', 'b', 'c', 'd', 'e', 'f', 'g'})};
    return {};
  });
  auto result = client->upload(0x1008, 0);
  ASSERT_FALSE(result);
  EXPECT_EQ(result.error().kind, SdoError::Kind::protocol);
  EXPECT_THAT(result.error().message, HasSubstr("toggle bit not alternated"));
  TearDown();
  ASSERT_FALSE(requests.empty());
  const can_frame& last = requests.back();
  EXPECT_EQ(last.data[0], 0x80);  // the client aborted the transfer
  EXPECT_EQ(last.data[4] | last.data[5] << 8 | last.data[6] << 16 | last.data[7] << 24, 0x05030000);
}

TEST_F(Cia402SdoWithScript, TimeoutAbortsTheTransfer) {
  start([](const can_frame&) -> std::vector<can_frame> { return {}; });  // hears, never answers
  auto result = [&] {
    const RunAhead ahead(clock, *transport);
    return client->write<std::uint32_t>(0x6081, 0, 1000);
  }();
  ASSERT_TRUE(result);
  EXPECT_EQ(result->kind, SdoError::Kind::timeout);
  EXPECT_THAT(result->message,
              HasSubstr("SDO download of 0x6081:00 to node 3: no answer within 300 ms"));
  TearDown();
  ASSERT_EQ(requests.size(), 2u);
  const can_frame& abort = requests.back();
  EXPECT_EQ(abort.data[0], 0x80);
  EXPECT_EQ(abort.data[1] | abort.data[2] << 8, 0x6081);
  EXPECT_EQ(abort.data[4] | abort.data[5] << 8 | abort.data[6] << 16 | abort.data[7] << 24,
            0x05040000);  // SDO protocol timed out
}

TEST_F(Cia402SdoWithScript, ShortAnswerIsAProtocolError) {
  start([](const can_frame&) -> std::vector<can_frame> { return {answer({0x43, 0x00, 0x10}, 3)}; });
  auto result = client->read<std::uint32_t>(0x1000, 0);
  ASSERT_FALSE(result);
  EXPECT_EQ(result.error().kind, SdoError::Kind::protocol);
  EXPECT_THAT(result.error().message, HasSubstr("malformed answer of 3 bytes"));
}

TEST_F(Cia402SdoWithScript, LateAnswerForAnotherObjectIsSkipped) {
  start([](const can_frame&) -> std::vector<can_frame> {
    return {answer({0x43, 0x41, 0x60, 0x00, 0x37, 0x02, 0, 0}),  // 0x6041: not asked for
            answer({0x43, 0x00, 0x10, 0x00, 0x92, 0x01, 0x02, 0x00})};
  });
  auto result = client->read<std::uint32_t>(0x1000, 0);
  ASSERT_TRUE(result) << result.error().message;
  EXPECT_EQ(result.value(), 0x00020192u);
}

TEST_F(Cia402SdoWithScript, AnnouncedSizeBeyondTheLimitIsRefused) {
  start([](const can_frame& request) -> std::vector<can_frame> {
    if (request.data[0] == 0x40) return {answer({0x41, 0x08, 0x10, 0x00, 0x00, 0x00, 0x10, 0x00})};
    return {};
  });
  auto result = client->upload(0x1008, 0);
  ASSERT_FALSE(result);
  EXPECT_THAT(result.error().message, HasSubstr("more than 4096 accepted"));
}

TEST_F(Cia402SdoWithScript, WrongCommandSpecifierIsAProtocolError) {
  start([](const can_frame&) -> std::vector<can_frame> {
    return {answer({0x60, 0x00, 0x10, 0x00, 0, 0, 0, 0})};  // a download answer to an upload
  });
  auto result = client->read<std::uint32_t>(0x1000, 0);
  ASSERT_FALSE(result);
  EXPECT_THAT(result.error().message, HasSubstr("unexpected command specifier 3"));
}

}  // namespace
