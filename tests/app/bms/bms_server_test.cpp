// The BMS server on loopback TCP: every field read back with its scaling
// and sign, the heartbeat, commands (disabled, allowed, not allowed, bad),
// illegal addresses, the client limit, idle and half-open connections,
// garbage and floods beside a well-behaved client and a publishing loop,
// start when the port is taken, and stop with clients connected.

#include "firetrack/app/bms/bms_server.hpp"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <future>
#include <memory>
#include <stdexcept>
#include <thread>

#include "firetrack/app/bms/register_map.hpp"
#include "firetrack/app/bms/snapshot_fill.hpp"
#include "test_clients.hpp"

namespace firetrack::app::bms {
namespace {

using testing::kDeadline;
using testing::ModbusClient;
using testing::RawSocket;
using testing::wait_for;

class BmsServerTest : public ::testing::Test {
 protected:
  BmsServerTest() { config_.port = 0; }  // a free port, whichever

  void start() {
    server_ = std::make_unique<BmsServer>(config_, publisher_, commands_);
    server_->start();
  }
  int port() const { return server_->port(); }

  void publish(const control::ControllerStatus& status, const LoopFigures& figures = {}) {
    StatusSnapshot snapshot;
    fill_status_snapshot(status, figures, snapshot);
    publisher_.publish(snapshot);
  }

  std::vector<std::uint16_t> read_all(ModbusClient& client) {
    std::vector<std::uint16_t> registers;
    EXPECT_TRUE(client.read_holding(0, kStatusRegisterCount, registers))
        << modbus_strerror(client.error());
    registers.resize(kStatusRegisterCount);
    return registers;
  }

  BmsServerConfig config_;
  StatusPublisher publisher_;
  BmsCommands commands_;
  std::unique_ptr<BmsServer> server_;
};

control::ControllerStatus known_status() {
  control::ControllerStatus status;
  status.state = control::SupervisorState::spray_track;
  status.alarm = true;
  status.estop = false;
  status.valve_open = true;
  status.pump_on = false;
  status.water_flow = true;
  status.water_kept_in_fault = false;
  status.joints = {-123.456, 45.674};
  status.target_m = Eigen::Vector2d(-12.346, 56.78);
  status.landing_m = Eigen::Vector2d(-11.0, 55.504);
  status.landing_error_m = 1.236;
  status.cycles = 0x1'0000'0007ULL;
  return status;
}

LoopFigures known_figures() {
  LoopFigures figures;
  figures.cycle_p50_us = 1234.4;
  figures.cycle_p99_us = 5678.6;
  figures.cycle_max_us = 70000.0;
  figures.overruns = 3;
  figures.uptime_s = 3725.9;
  figures.incidents = 2;
  figures.fires_confirmed = 3;
  figures.fires_out = 1;
  return figures;
}

TEST_F(BmsServerTest, ReadsEveryFieldWithItsScalingAndSign) {
  start();
  publish(known_status(), known_figures());
  ModbusClient client(port());
  ASSERT_TRUE(client.connected());
  const std::vector<std::uint16_t> holding = read_all(client);
  std::vector<std::uint16_t> input;
  ASSERT_TRUE(client.read_input(0, kStatusRegisterCount, input));
  EXPECT_EQ(holding, input);  // the same block through functions 3 and 4
  const std::uint16_t* r = holding.data();
  EXPECT_EQ(r[reg::map_version], kBmsMapVersion);
  EXPECT_EQ(r[reg::status_count], kStatusRegisterCount);
  EXPECT_EQ(uint32_at(r, reg::heartbeat), 7U);  // low 32 bits
  EXPECT_EQ(r[reg::state], 4);                  // spray_track
  EXPECT_EQ(r[reg::fault_bits], 0);
  EXPECT_EQ(r[reg::flags],
            kFlagPublished | kFlagFireValid | kFlagLandingValid | kFlagLandingErrorValid);
  EXPECT_EQ(r[reg::alarm], 1);
  EXPECT_EQ(r[reg::estop], 0);
  EXPECT_EQ(r[reg::maintenance], 0);
  EXPECT_EQ(r[reg::valve_open], 1);
  EXPECT_EQ(r[reg::pump_on], 0);
  EXPECT_EQ(r[reg::water_flow], 1);
  EXPECT_EQ(r[reg::water_kept_in_fault], 0);
  EXPECT_EQ(r[reg::fires_confirmed], 3);
  EXPECT_EQ(r[reg::fires_out], 1);
  EXPECT_EQ(int16_at(r, reg::fire_x_cm), -1235);
  EXPECT_EQ(int16_at(r, reg::fire_y_cm), 5678);
  EXPECT_EQ(int16_at(r, reg::landing_x_cm), -1100);
  EXPECT_EQ(int16_at(r, reg::landing_y_cm), 5550);
  EXPECT_EQ(r[reg::landing_error_cm], 124);
  EXPECT_EQ(int32_at(r, reg::theta1_cdeg), -12346);
  EXPECT_EQ(int32_at(r, reg::theta2_cdeg), 4567);
  EXPECT_EQ(uint32_at(r, reg::cycle_p50_us), 1234U);
  EXPECT_EQ(uint32_at(r, reg::cycle_p99_us), 5679U);
  EXPECT_EQ(uint32_at(r, reg::cycle_max_us), 70000U);  // past 16 bits
  EXPECT_EQ(uint32_at(r, reg::overruns), 3U);
  EXPECT_EQ(uint32_at(r, reg::uptime_s), 3725U);
  EXPECT_EQ(uint32_at(r, reg::incidents), 2U);
  EXPECT_EQ(r[reg::commands_enabled], 0);
  EXPECT_EQ(r[reg::last_command], 0);
  EXPECT_EQ(r[reg::last_command_result], 0);
  EXPECT_EQ(r[reg::command_sequence], 0);
  // Any unit id is answered; a part of the block reads the same.
  std::vector<std::uint16_t> part;
  ASSERT_TRUE(client.read_input(reg::theta1_cdeg, 2, part));
  EXPECT_EQ(int32_at(part.data(), 0), -12346);
}

TEST_F(BmsServerTest, BeforeTheFirstPublishNothingIsClaimed) {
  start();
  ModbusClient client(port());
  const std::vector<std::uint16_t> registers = read_all(client);
  EXPECT_EQ(registers[reg::map_version], kBmsMapVersion);
  EXPECT_EQ(registers[reg::flags], 0);
  EXPECT_EQ(registers[reg::fire_x_cm], 0x8000);
  EXPECT_EQ(registers[reg::landing_error_cm], 0xFFFF);
}

TEST_F(BmsServerTest, FaultBitsAndAbsentPositions) {
  start();
  control::ControllerStatus status;
  status.state = control::SupervisorState::fault;
  status.fault = control::TransitionReason::flow_lost;
  status.estop = true;
  publish(status);
  ModbusClient client(port());
  const std::vector<std::uint16_t> registers = read_all(client);
  EXPECT_EQ(registers[reg::state], 7);
  EXPECT_EQ(registers[reg::fault_bits], 1U << 7);
  EXPECT_EQ(registers[reg::estop], 1);
  EXPECT_EQ(registers[reg::flags], kFlagPublished);
  EXPECT_EQ(registers[reg::fire_x_cm], 0x8000);
  EXPECT_EQ(registers[reg::fire_y_cm], 0x8000);
  EXPECT_EQ(registers[reg::landing_x_cm], 0x8000);
  EXPECT_EQ(registers[reg::landing_error_cm], 0xFFFF);
}

TEST_F(BmsServerTest, HeartbeatChangesBetweenPublishes) {
  start();
  ModbusClient client(port());
  control::ControllerStatus status;
  status.cycles = 41;
  publish(status);
  const std::uint32_t first = uint32_at(read_all(client).data(), reg::heartbeat);
  status.cycles = 42;
  publish(status);
  const std::uint32_t second = uint32_at(read_all(client).data(), reg::heartbeat);
  EXPECT_EQ(first, 41U);
  EXPECT_EQ(second, 42U);
}

TEST_F(BmsServerTest, WritesWhenCommandsAreDisabledAreIllegalFunctions) {
  config_.allowed_clients = {"127.0.0.1"};  // allowed, but commands are off
  start();
  ModbusClient client(port());
  // Every command, by both write functions.
  for (int code = 1; code <= static_cast<int>(kLastCommandCode); ++code) {
    EXPECT_FALSE(client.write_register(reg::command, code)) << code;
    EXPECT_EQ(client.error(), EMBXILFUN) << code;
    EXPECT_FALSE(client.write_registers(reg::command, {static_cast<std::uint16_t>(code)})) << code;
    EXPECT_EQ(client.error(), EMBXILFUN) << code;
  }
  EXPECT_FALSE(commands_.take().any());
  EXPECT_EQ(read_all(client)[reg::commands_enabled], 0);
}

TEST_F(BmsServerTest, CommandsFromAnAllowedClientArrive) {
  config_.commands_enabled = true;
  config_.allowed_clients = {"127.0.0.0/8"};
  start();
  ModbusClient client(port());
  ASSERT_TRUE(client.write_register(reg::command, 1)) << modbus_strerror(client.error());
  std::vector<std::uint16_t> registers = read_all(client);
  EXPECT_EQ(registers[reg::commands_enabled], 1);
  EXPECT_EQ(registers[reg::last_command], 1);
  EXPECT_EQ(registers[reg::last_command_result], 1);  // pending: not yet taken
  EXPECT_EQ(registers[reg::command_sequence], 1);
  // The answer came after the post: the control thread's next take has it.
  BmsRequests requests = commands_.take();
  EXPECT_TRUE(requests.reset_fault);
  EXPECT_FALSE(requests.maintenance.has_value());
  registers = read_all(client);
  EXPECT_EQ(registers[reg::last_command_result], 2);  // delivered
  // The control loop could not act on it: shown as lapsed.
  commands_.lapse(requests.sequence, CommandCode::reset_fault);
  EXPECT_EQ(read_all(client)[reg::last_command_result], 4);

  ASSERT_TRUE(client.write_registers(reg::command, {2}));  // function 16
  ASSERT_TRUE(client.write_register(reg::command, 4));
  requests = commands_.take();
  ASSERT_TRUE(requests.maintenance.has_value());
  EXPECT_TRUE(*requests.maintenance);
  EXPECT_TRUE(requests.acknowledge);
  EXPECT_FALSE(requests.reset_fault);
  ASSERT_TRUE(client.write_register(reg::command, 3));
  requests = commands_.take();
  ASSERT_TRUE(requests.maintenance.has_value());
  EXPECT_FALSE(*requests.maintenance);
  EXPECT_EQ(read_all(client)[reg::command_sequence], 4);
  ASSERT_TRUE(client.write_register(reg::command, 5));
  ASSERT_TRUE(client.write_registers(reg::command, {6}));
  requests = commands_.take();
  EXPECT_TRUE(requests.start_test_shots);
  EXPECT_TRUE(requests.reset_aim_map);
  EXPECT_FALSE(requests.maintenance.has_value());
  EXPECT_EQ(read_all(client)[reg::command_sequence], 6);

  std::vector<std::uint16_t> command_register;
  ASSERT_TRUE(client.read_holding(reg::command, 1, command_register));
  EXPECT_EQ(command_register[0], 0);  // reads as 0

  EXPECT_FALSE(client.write_register(reg::command, 9));
  EXPECT_EQ(client.error(), EMBXILVAL);
  EXPECT_FALSE(commands_.take().any());
  registers = read_all(client);
  EXPECT_EQ(registers[reg::last_command], 9);
  EXPECT_EQ(registers[reg::last_command_result], 3);  // bad value
  EXPECT_EQ(registers[reg::command_sequence], 6);     // not accepted

  EXPECT_FALSE(client.write_register(reg::heartbeat, 1));
  EXPECT_EQ(client.error(), EMBXILADD);
  EXPECT_FALSE(commands_.take().any());
  EXPECT_EQ(server_->counters().commands_accepted, 6U);
}

TEST_F(BmsServerTest, CommandsFromAnotherAddressAreRefused) {
  config_.commands_enabled = true;
  config_.allowed_clients = {"10.0.0.1"};
  start();
  ModbusClient client(port());  // from 127.0.0.1
  for (int code = 1; code <= static_cast<int>(kLastCommandCode); ++code) {
    EXPECT_FALSE(client.write_register(reg::command, code)) << code;
    EXPECT_EQ(client.error(), EMBXILFUN) << code;
    EXPECT_FALSE(client.write_registers(reg::command, {static_cast<std::uint16_t>(code)})) << code;
    EXPECT_EQ(client.error(), EMBXILFUN) << code;
  }
  EXPECT_FALSE(commands_.take().any());
  const std::vector<std::uint16_t> registers = read_all(client);  // reading is still fine
  EXPECT_EQ(registers[reg::last_command], 0);
  EXPECT_EQ(registers[reg::last_command_result], 0);
}

TEST_F(BmsServerTest, AddressesOutsideTheMapAreIllegal) {
  start();
  ModbusClient client(port());
  std::vector<std::uint16_t> values;
  EXPECT_FALSE(client.read_holding(0, kStatusRegisterCount + 1, values));
  EXPECT_EQ(client.error(), EMBXILADD);
  EXPECT_FALSE(client.read_holding(kStatusRegisterCount, 1, values));
  EXPECT_EQ(client.error(), EMBXILADD);
  EXPECT_FALSE(client.read_input(reg::command, 1, values));
  EXPECT_EQ(client.error(), EMBXILADD);
  EXPECT_FALSE(client.read_holding(60000, 10, values));
  EXPECT_EQ(client.error(), EMBXILADD);
  // The connection is still good after each.
  EXPECT_TRUE(client.read_holding(0, 1, values));
  // A count libmodbus's client would not even send, and a function there is
  // none of, through a raw socket.
  RawSocket raw(port());
  ASSERT_TRUE(raw.send_bytes(testing::read_request(7, MODBUS_FC_READ_HOLDING_REGISTERS, 0, 0)));
  const std::vector<std::uint8_t> zero = raw.receive(9);
  ASSERT_EQ(zero.size(), 9U);
  EXPECT_EQ(zero[0], 0);
  EXPECT_EQ(zero[1], 7);  // the transaction id echoed
  EXPECT_EQ(zero[7], 0x83);
  EXPECT_EQ(zero[8], MODBUS_EXCEPTION_ILLEGAL_DATA_VALUE);
  ASSERT_TRUE(raw.send_bytes(testing::read_request(8, MODBUS_FC_READ_COILS, 0, 1, 9)));
  const std::vector<std::uint8_t> coils = raw.receive(9);
  ASSERT_EQ(coils.size(), 9U);
  EXPECT_EQ(coils[6], 9);  // the unit id echoed
  EXPECT_EQ(coils[7], 0x81);
  EXPECT_EQ(coils[8], MODBUS_EXCEPTION_ILLEGAL_FUNCTION);
}

TEST_F(BmsServerTest, TheClientPastTheLimitIsClosedWhileTheOthersAreServed) {
  start();
  std::vector<std::unique_ptr<ModbusClient>> clients;
  std::vector<std::uint16_t> values;
  for (int index = 0; index < 8; ++index) {
    clients.push_back(std::make_unique<ModbusClient>(port()));
    ASSERT_TRUE(clients.back()->connected());
    ASSERT_TRUE(clients.back()->read_holding(0, 2, values)) << "client " << index + 1;
  }
  ModbusClient ninth(port());  // the kernel completes the handshake; the server closes it
  EXPECT_FALSE(ninth.read_holding(0, 2, values));
  EXPECT_EQ(server_->counters().connections_refused, 1U);
  for (auto& client : clients) EXPECT_TRUE(client->read_holding(0, 2, values));
  EXPECT_EQ(server_->counters().clients_connected, 8);
  // Once one leaves, a new client is served.
  clients.pop_back();
  ASSERT_TRUE(wait_for([&] { return server_->counters().clients_connected == 7; }));
  ModbusClient late(port());
  EXPECT_TRUE(late.read_holding(0, 2, values));
}

TEST_F(BmsServerTest, IdleTimeoutClosesASilentClient) {
  config_.idle_timeout_s = 0.2;
  start();
  RawSocket silent(port());
  ASSERT_TRUE(silent.connected());
  EXPECT_TRUE(silent.wait_closed());
  EXPECT_EQ(server_->counters().closed_idle, 1U);
}

TEST_F(BmsServerTest, HalfAFrameIsClosedAfterTheFrameTimeout) {
  config_.frame_timeout_s = 0.2;
  start();
  ModbusClient client(port());
  RawSocket half(port());
  std::vector<std::uint8_t> request = testing::read_request(1, 3, 0, 2);
  request.resize(8);  // header and function code, no address or count
  ASSERT_TRUE(half.send_bytes(request));
  std::vector<std::uint16_t> values;
  EXPECT_TRUE(client.read_holding(0, 2, values));  // served meanwhile
  EXPECT_TRUE(half.wait_closed());
  EXPECT_EQ(server_->counters().closed_incomplete, 1U);
  EXPECT_TRUE(client.read_holding(0, 2, values));
}

TEST_F(BmsServerTest, GarbageClosesOnlyItsConnection) {
  start();
  ModbusClient client(port());
  RawSocket http(port());
  const std::string text = "GET / HTTP/1.1\r\nHost: firetrack\r\n\r\n";
  ASSERT_TRUE(http.send_bytes(std::vector<std::uint8_t>(text.begin(), text.end())));
  EXPECT_TRUE(http.wait_closed());
  RawSocket exception_code(port());
  ASSERT_TRUE(exception_code.send_bytes({0, 1, 0, 0, 0, 2, 1, 0x83}));
  EXPECT_TRUE(exception_code.wait_closed());
  RawSocket length(port());
  ASSERT_TRUE(length.send_bytes({0, 1, 0, 0, 0xFF, 0xFF, 1, 3}));
  EXPECT_TRUE(length.wait_closed());
  EXPECT_EQ(server_->counters().closed_malformed, 3U);
  std::vector<std::uint16_t> values;
  EXPECT_TRUE(client.read_holding(0, kStatusRegisterCount, values));
}

TEST_F(BmsServerTest, AFloodNeitherStopsOtherClientsNorBlocksPublishing) {
  config_.max_clients = 4;
  start();
  // The flood: requests written as fast as the socket takes them, the
  // answers drained by a thread of their own so that the server keeps
  // sending rather than closing the flooder.
  RawSocket flooder(port());
  ASSERT_TRUE(flooder.connected());
  std::vector<std::uint8_t> burst;
  for (int index = 0; index < 500; ++index) {
    const auto request =
        testing::read_request(static_cast<std::uint16_t>(index), 4, 0, kStatusRegisterCount);
    burst.insert(burst.end(), request.begin(), request.end());
  }
  std::atomic<bool> flooding{true};
  std::thread flood([&] {
    while (flooding.load() && flooder.send_bytes(burst)) {
    }
  });
  std::thread drain([&] {
    while (flooding.load()) flooder.receive(1 << 16, std::chrono::milliseconds(10));
  });
  ASSERT_TRUE(wait_for([&] { return server_->counters().requests_answered > 1000; }));
  // The control loop's side: publishes run to the end while the flood goes on.
  std::promise<std::uint64_t> published;
  std::future<std::uint64_t> published_result = published.get_future();
  std::thread loop([&] {
    StatusSnapshot snapshot;
    for (std::uint64_t cycle = 1; cycle <= 200000; ++cycle) {
      snapshot.heartbeat = cycle;
      publisher_.publish(snapshot);
    }
    published.set_value(publisher_.publications());
  });
  ModbusClient client(port());
  std::vector<std::uint16_t> values;
  int answered = 0;
  for (int index = 0; index < 50; ++index) {
    if (client.read_holding(0, kStatusRegisterCount, values)) ++answered;
  }
  EXPECT_EQ(answered, 50);
  ASSERT_EQ(published_result.wait_for(std::chrono::seconds(30)), std::future_status::ready);
  EXPECT_EQ(published_result.get(), 200000U);
  loop.join();
  const std::uint64_t answered_during = server_->counters().requests_answered;
  flooding.store(false);
  flood.join();  // its last send ends once the server has read it, or closed the flooder
  drain.join();
  EXPECT_GT(answered_during, 1000U + 50U);
  EXPECT_TRUE(client.read_holding(0, kStatusRegisterCount, values));
  EXPECT_EQ(uint32_at(values.data(), reg::heartbeat), 200000U);
}

TEST_F(BmsServerTest, AClientThatNeverReadsItsAnswersIsClosed) {
  start();
  RawSocket flooder(port());
  ASSERT_TRUE(flooder.connected());
  const int small = 4096;  // its window fills soon
  setsockopt(flooder.fd(), SOL_SOCKET, SO_RCVBUF, &small, sizeof small);
  const std::vector<std::uint8_t> request = testing::read_request(1, 3, 0, kStatusRegisterCount);
  std::vector<std::uint8_t> stream;
  for (int index = 0; index < 1000; ++index) {
    stream.insert(stream.end(), request.begin(), request.end());
  }
  ModbusClient client(port());
  std::vector<std::uint16_t> values;
  // Requests sent as fast as they are taken, whole frames in order, until
  // the server gives up on the flooder. Which protection acts first depends
  // on the kernel's buffers: its answers can no longer be sent, or its
  // stream stalls mid-frame (frame_timeout_s).
  const auto closed = [&] {
    const BmsServerCounters counters = server_->counters();
    return counters.closed_send_failed + counters.closed_incomplete;
  };
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  std::size_t offset = 0;
  while (closed() == 0 && std::chrono::steady_clock::now() < give_up) {
    const ssize_t sent = ::send(flooder.fd(), stream.data() + offset, stream.size() - offset,
                                MSG_NOSIGNAL | MSG_DONTWAIT);
    if (sent > 0) {
      offset = (offset + static_cast<std::size_t>(sent)) % stream.size();
    } else if (sent < 0 && errno != EAGAIN && errno != EWOULDBLOCK) {
      break;  // reset by the server
    } else {
      pollfd descriptor{flooder.fd(), POLLOUT, 0};
      ::poll(&descriptor, 1, 10);
    }
  }
  EXPECT_TRUE(wait_for([&] { return closed() == 1; }));
  EXPECT_TRUE(flooder.wait_closed());  // a reset, not a close stuck behind unread answers
  EXPECT_TRUE(client.read_holding(0, 2, values));
  EXPECT_EQ(server_->counters().clients_connected, 1);
}

TEST_F(BmsServerTest, StartNamesTheAddressAndPortItCannotListenOn) {
  const int taken = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::bind(taken, reinterpret_cast<sockaddr*>(&address), sizeof address), 0);
  ASSERT_EQ(::listen(taken, 1), 0);
  socklen_t length = sizeof address;
  getsockname(taken, reinterpret_cast<sockaddr*>(&address), &length);
  config_.port = ntohs(address.sin_port);
  BmsServer server(config_, publisher_, commands_);
  try {
    server.start();
    ADD_FAILURE() << "start() listened on a port in use";
  } catch (const std::runtime_error& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("127.0.0.1:" + std::to_string(config_.port)), std::string::npos)
        << message;
    EXPECT_NE(message.find("in use"), std::string::npos) << message;
  }
  EXPECT_FALSE(server.running());
  ::close(taken);
}

TEST_F(BmsServerTest, ABadConfigurationIsRefusedAtConstruction) {
  BmsServerConfig bad = config_;
  bad.address = "localhost";
  EXPECT_THROW(BmsServer(bad, publisher_, commands_), std::invalid_argument);
  bad = config_;
  bad.allowed_clients = {"10.0.0.0/40"};
  EXPECT_THROW(BmsServer(bad, publisher_, commands_), std::invalid_argument);
}

TEST_F(BmsServerTest, StopReturnsWithClientsStillConnected) {
  start();
  std::vector<std::unique_ptr<ModbusClient>> clients;
  std::vector<std::uint16_t> values;
  for (int index = 0; index < 3; ++index) {
    clients.push_back(std::make_unique<ModbusClient>(port()));
    ASSERT_TRUE(clients.back()->read_holding(0, 1, values));
  }
  RawSocket half(port());
  ASSERT_TRUE(half.send_bytes({0, 1, 0}));  // mid-frame
  ASSERT_TRUE(wait_for([&] { return server_->counters().clients_connected == 4; }));
  auto stopped = std::async(std::launch::async, [&] { server_->stop(); });
  ASSERT_EQ(stopped.wait_for(kDeadline), std::future_status::ready);
  EXPECT_FALSE(server_->running());
  EXPECT_TRUE(half.wait_closed());
  EXPECT_FALSE(clients.front()->read_holding(0, 1, values));
  server_->stop();  // again: nothing
}

}  // namespace
}  // namespace firetrack::app::bms
