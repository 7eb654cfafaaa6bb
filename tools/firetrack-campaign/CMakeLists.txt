add_executable(firetrack-campaign main.cpp default_config.cpp)
set_source_files_properties(default_config.cpp PROPERTIES COMPILE_DEFINITIONS
  FIRETRACK_DEFAULT_SIM_CONFIG="${PROJECT_SOURCE_DIR}/config/sim.toml")
target_link_libraries(firetrack-campaign PRIVATE firetrack_campaign CLI11::CLI11 firetrack_warnings)
