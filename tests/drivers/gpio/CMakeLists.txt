# The GPIO driver through its seam (fake chips, fake clock), and on real
# lines of a gpio-sim chip where the kernel offers one (label hardware).
add_library(drivers_gpio_test_support STATIC fake_gpio.cpp)
target_include_directories(drivers_gpio_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(drivers_gpio_test_support
  PUBLIC firetrack_driver_gpio firetrack_test_clocks spdlog::spdlog PRIVATE firetrack_warnings)

firetrack_add_test(drivers_gpio_test
  SOURCES gpio_config_test.cpp gpio_input_test.cpp gpio_output_test.cpp filter_sequencer_test.cpp
          gpio_filter_switch_test.cpp gpio_devices_test.cpp libgpiod_line_provider_test.cpp
  LIBRARIES drivers_gpio_test_support firetrack_config)

firetrack_add_test(drivers_gpio_hardware_test
  SOURCES gpio_sim_test.cpp gpio_sim_chip.cpp
  LIBRARIES firetrack_driver_gpio firetrack_test_clocks spdlog::spdlog
  LABELS hardware)

# The real libgpiod provider and libgpiodcxx on chips of an in-memory GPIO
# kernel: fake_libgpiod.cpp defines libgpiod's C functions in the test
# program itself, where they take precedence over libgpiod.so.2's
# (fake_libgpiod.cpp says why). Its sources go straight into the program, not
# into a static library, so that no definition is left out of the link.
firetrack_add_test(drivers_gpio_libgpiod_fake_test
  SOURCES libgpiod_fake_chip_test.cpp fake_gpio_kernel.cpp fake_libgpiod.cpp
  LIBRARIES firetrack_driver_gpio PkgConfig::GPIODCXX firetrack_test_clocks spdlog::spdlog)
