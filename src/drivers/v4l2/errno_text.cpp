#include "errno_text.hpp"

#include <cstring>

namespace firetrack::drivers::v4l2_detail {

std::string errno_text(int error_number) {
  // The glibc _np functions are thread-safe, unlike strerror().
  const char* description = strerrordesc_np(error_number);
  const char* name = strerrorname_np(error_number);
  const std::string number = "errno " + std::to_string(error_number);
  if (description == nullptr) return number;
  return std::string(description) + " (" + (name != nullptr ? std::string(name) : number) + ")";
}

}  // namespace firetrack::drivers::v4l2_detail
