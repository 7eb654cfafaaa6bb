# Warnings are errors on the project's own code only; third-party headers come
# in through imported targets, which CMake marks as system includes.
add_library(firetrack_warnings INTERFACE)
target_compile_options(firetrack_warnings INTERFACE -Wall -Wextra -Wpedantic -Werror)
