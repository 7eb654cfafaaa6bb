# The geometry subcommands in main.cpp; each commissioning subcommand in its
# own *_command.cpp, registering itself (subcommand_registry.hpp).
file(GLOB calibrate_commands CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_command.cpp)
add_executable(firetrack-calibrate main.cpp geometry_commands.cpp subcommand_registry.cpp
                                   ${calibrate_commands})
target_include_directories(firetrack-calibrate PRIVATE ${PROJECT_SOURCE_DIR}/tools)
target_link_libraries(firetrack-calibrate PRIVATE firetrack_app CLI11::CLI11 nlohmann_json::nlohmann_json
                                                  firetrack_warnings)
# The commissioning subcommands' own libraries, where they exist.
foreach(part firetrack_calibration_install firetrack_calibration_intrinsics firetrack_calibration_shots)
  if(TARGET ${part})
    target_link_libraries(firetrack-calibrate PRIVATE ${part})
  endif()
endforeach()
