add_executable(firetrack-sim main.cpp)
target_compile_definitions(firetrack-sim PRIVATE
  FIRETRACK_DEFAULT_SIM_CONFIG="${PROJECT_SOURCE_DIR}/config/sim.toml")
target_link_libraries(firetrack-sim PRIVATE firetrack_harness CLI11::CLI11 firetrack_warnings)
