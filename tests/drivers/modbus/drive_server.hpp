#pragma once
// The other end of the wire for the driver's tests: a thread that takes
// Modbus requests from a pty master (RTU) or a loopback TCP connection,
// hands each to the simulated drive with that unit id, answers through
// libmodbus (modbus_reply on a mapping), and injects faults on the way:
// silence, exception responses, damaged CRCs, garbage bytes, answers held
// back until the test releases them.
//
// Requests are framed here rather than by modbus_receive, because one
// libmodbus RTU server context answers a single unit id and this line
// carries two; the answers come from libmodbus itself (written into a
// socket pair, so that a fault can be applied before they go out).

#include <modbus/modbus.h>

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <thread>
#include <vector>

#include "drive_simulator.hpp"

namespace firetrack::drivers::testing {

class DriveServer {
 public:
  // Answers on `serial_fd` (a pty master; not owned).
  static std::unique_ptr<DriveServer> rtu(int serial_fd);
  // Listens on 127.0.0.1 at a free port.
  static std::unique_ptr<DriveServer> tcp();
  ~DriveServer();

  int port() const { return port_; }
  void add_drive(int unit_id, DriveSimulator& drive);
  void start();
  void stop();  // joins the thread; idempotent

  // Fault injection; each applies to the next requests of any unit.
  void set_silent(bool silent);
  void silence_unit(int unit_id, bool silent);  // one drive of several stops answering
  void answer_with_exception(int exception_code, int count);
  void corrupt_crc(int count);   // RTU: the answer's last byte flipped
  void send_garbage(int count);  // the answer replaced by bytes that are none
  // Answers wait until release(); wait_until_held() returns once one does.
  void hold_answers();
  bool wait_until_held();
  void release();
  void drop_connection();  // TCP: closes the client's connection

  std::uint64_t requests_seen() const { return requests_seen_; }
  std::uint64_t requests_for(int unit_id) const;

 private:
  enum class Framing { rtu, tcp };
  DriveServer(Framing framing, int serial_fd);

  void run();
  void read_input(int fd);
  bool take_frame(std::vector<std::uint8_t>& frame);
  void handle(const std::vector<std::uint8_t>& frame);
  std::vector<std::uint8_t> collect_answer();
  void close_client();

  const Framing framing_;
  modbus_t* reply_context_ = nullptr;  // writes its answers into capture_fds_[0]
  int capture_fds_[2] = {-1, -1};
  int serial_fd_ = -1;
  int listen_fd_ = -1;
  int client_fd_ = -1;
  int port_ = 0;
  std::vector<std::uint8_t> input_;
  std::map<int, DriveSimulator*> drives_;
  std::map<int, std::uint64_t> requests_by_unit_;

  mutable std::mutex mutex_;
  std::condition_variable changed_;
  bool silent_ = false;
  std::set<int> silent_units_;
  int exceptions_left_ = 0;
  int exception_code_ = 0;
  int crc_damage_left_ = 0;
  int garbage_left_ = 0;
  bool hold_ = false;
  bool held_ = false;
  bool drop_requested_ = false;
  bool stopping_ = false;

  std::atomic<std::uint64_t> requests_seen_{0};
  std::thread thread_;
};

}  // namespace firetrack::drivers::testing
