// errno as text: the C library's description with the symbolic name, and
// the bare number where the library knows neither.

#include "firetrack/common/errno_text.hpp"

#include <gtest/gtest.h>

#include <cerrno>

namespace firetrack {
namespace {

TEST(ErrnoText, GivesTheDescriptionAndTheSymbolicName) {
  EXPECT_EQ(errno_text(ENOSPC), "No space left on device (ENOSPC)");
  EXPECT_EQ(errno_text(ENODEV), "No such device (ENODEV)");
  EXPECT_EQ(errno_text(EIO), "Input/output error (EIO)");
}

TEST(ErrnoText, AnUnknownNumberIsTheNumber) {
  EXPECT_EQ(errno_text(4242), "errno 4242");
  EXPECT_EQ(errno_text(-3), "errno -3");
}

}  // namespace
}  // namespace firetrack
