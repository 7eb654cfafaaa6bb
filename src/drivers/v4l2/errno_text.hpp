#pragma once
// errno as an integrator reads it: the description and the symbolic name,
// "No such device (ENODEV)".

#include <string>

namespace firetrack::drivers::v4l2_detail {

std::string errno_text(int error_number);

}  // namespace firetrack::drivers::v4l2_detail
