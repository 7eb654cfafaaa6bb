# GPIO lines (inputs, outputs) and the IR-filter switch on libgpiod 1.6.
find_package(Threads REQUIRED)
add_library(firetrack_driver_gpio
  line_provider.cpp
  libgpiod_line_provider.cpp
  gpio_config.cpp
  gpio_section.cpp
  line_health.cpp
  gpio_input.cpp
  gpio_output.cpp
  filter_sequencer.cpp
  gpio_filter_switch.cpp
  gpio_devices.cpp)
target_include_directories(firetrack_driver_gpio PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(firetrack_driver_gpio
  PUBLIC firetrack_config
  PRIVATE PkgConfig::GPIODCXX spdlog::spdlog Threads::Threads firetrack_warnings)
