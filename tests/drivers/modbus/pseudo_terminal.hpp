#pragma once
// A pseudo-terminal pair standing in for an RS-485 adapter: the driver
// opens the slave side by its path, as it would /dev/ttyUSB0, and the
// simulated drives answer on the master side. The pair keeps a slave
// descriptor of its own open, in raw mode, so that the master neither
// echoes nor hangs up while the driver closes and reopens the port.

#include <string>

namespace firetrack::drivers::testing {

class PseudoTerminal {
 public:
  PseudoTerminal();  // throws std::runtime_error where the system has no ptys
  ~PseudoTerminal();
  PseudoTerminal(const PseudoTerminal&) = delete;
  PseudoTerminal& operator=(const PseudoTerminal&) = delete;

  const std::string& slave_path() const { return slave_path_; }
  int master_fd() const { return master_fd_; }
  // Closes both sides: the device vanishes, as an unplugged adapter does.
  void vanish();

 private:
  int master_fd_ = -1;
  int held_slave_fd_ = -1;
  std::string slave_path_;
};

}  // namespace firetrack::drivers::testing
