# Scenario files: the simulated world's truth, read from TOML with the same
# schema reader as the controller's configuration. firetrack_config is public
# because callers catch its config::ConfigError.
add_library(firetrack_scenario STATIC scenario.cpp)
target_include_directories(firetrack_scenario PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(firetrack_scenario PUBLIC firetrack_config PRIVATE firetrack_warnings)
