#include "pseudo_terminal.hpp"

#include <fcntl.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

namespace firetrack::drivers::testing {

PseudoTerminal::PseudoTerminal() {
  master_fd_ = posix_openpt(O_RDWR | O_NOCTTY);
  if (master_fd_ < 0) throw std::runtime_error(std::string("posix_openpt: ") + strerror(errno));
  if (grantpt(master_fd_) != 0 || unlockpt(master_fd_) != 0) {
    const std::string error = strerror(errno);
    ::close(master_fd_);
    throw std::runtime_error("grantpt/unlockpt: " + error);
  }
  char name[128];
  if (ptsname_r(master_fd_, name, sizeof name) != 0) {
    const std::string error = strerror(errno);
    ::close(master_fd_);
    throw std::runtime_error("ptsname_r: " + error);
  }
  slave_path_ = name;
  held_slave_fd_ = ::open(name, O_RDWR | O_NOCTTY);
  if (held_slave_fd_ < 0) {
    const std::string error = strerror(errno);
    ::close(master_fd_);
    throw std::runtime_error("open " + slave_path_ + ": " + error);
  }
  termios settings{};
  tcgetattr(held_slave_fd_, &settings);
  cfmakeraw(&settings);
  tcsetattr(held_slave_fd_, TCSANOW, &settings);
  // The server polls the master; reads must never block it.
  fcntl(master_fd_, F_SETFL, fcntl(master_fd_, F_GETFL) | O_NONBLOCK);
}

PseudoTerminal::~PseudoTerminal() { vanish(); }

void PseudoTerminal::vanish() {
  if (held_slave_fd_ >= 0) ::close(held_slave_fd_);
  if (master_fd_ >= 0) ::close(master_fd_);
  held_slave_fd_ = -1;
  master_fd_ = -1;
}

}  // namespace firetrack::drivers::testing
