#pragma once
// errno as an operator reads it: "No space left on device (ENOSPC)".

#include <string>

namespace firetrack::app::records::detail {

std::string errno_text(int error_number);

}  // namespace firetrack::app::records::detail
