#include "sim_daemon_config.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <fstream>

namespace firetrack::testing_support {
namespace {

const std::filesystem::path kSource(FIRETRACK_SOURCE_DIR);

void replace_once(std::string& text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  if (at == std::string::npos) throw std::runtime_error("sim.toml no longer has: " + from);
  text.replace(at, from.size(), to);
}

}  // namespace

int free_port() {
  const int socket_fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  bind(socket_fd, reinterpret_cast<sockaddr*>(&address), sizeof address);
  socklen_t length = sizeof address;
  getsockname(socket_fd, reinterpret_cast<sockaddr*>(&address), &length);
  close(socket_fd);
  return ntohs(address.sin_port);
}

std::filesystem::path sim_config(const std::string& name, const std::string& scenario, double speed,
                                 int bms_port) {
  std::ifstream in(kSource / "config" / "sim.toml");
  std::stringstream text;
  text << in.rdbuf();
  std::string config = text.str();
  replace_once(config, "\"../scenarios/paper_45_45.toml\"",
               text_of('"', (kSource / "scenarios" / scenario).string(), '"'));
  replace_once(config, "speed = 1.0", text_of("speed = ", speed));
  replace_once(
      config, "\"../records/aim_map.json\"",
      text_of('"', (std::filesystem::temp_directory_path() / (name + ".aim_map.json")).string(),
              '"'));
  replace_once(config, "port = 1502", text_of("port = ", bms_port));
  // Tests run side by side: the live view's fixed port would be taken by
  // whichever started first (its own tests give it a free port).
  replace_once(config, "[liveview]\nenabled = true", "[liveview]\nenabled = false");
  const std::filesystem::path path = std::filesystem::temp_directory_path() / name;
  std::ofstream(path) << config;
  return path;
}

std::filesystem::path fresh_folder(const std::string& name) {
  const std::filesystem::path folder = std::filesystem::temp_directory_path() / name;
  std::filesystem::remove_all(folder);
  return folder;
}

}  // namespace firetrack::testing_support
