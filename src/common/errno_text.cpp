#include "firetrack/common/errno_text.hpp"

#include <cstring>

namespace firetrack {

std::string errno_text(int error_number) {
  // The glibc _np functions return static strings (or null), so they are
  // thread-safe where strerror() is not.
  const char* description = strerrordesc_np(error_number);
  const char* symbol = strerrorname_np(error_number);
  const std::string number = "errno " + std::to_string(error_number);
  if (description == nullptr) return number;
  return std::string(description) + " (" + (symbol != nullptr ? std::string(symbol) : number) + ")";
}

}  // namespace firetrack
