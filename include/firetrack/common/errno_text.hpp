#pragma once
// errno as an operator or integrator reads it: the description and the
// symbolic name, "No space left on device (ENOSPC)"; "errno 4242" for a
// number the C library does not know. Thread-safe, unlike strerror().

#include <string>

namespace firetrack {

std::string errno_text(int error_number);

}  // namespace firetrack
