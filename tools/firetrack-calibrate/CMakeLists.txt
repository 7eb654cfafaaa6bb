add_executable(firetrack-calibrate main.cpp geometry_commands.cpp)
target_include_directories(firetrack-calibrate PRIVATE ${PROJECT_SOURCE_DIR}/tools)
target_link_libraries(firetrack-calibrate PRIVATE firetrack_app CLI11::CLI11 nlohmann_json::nlohmann_json
                                                  firetrack_warnings)
