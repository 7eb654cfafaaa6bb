add_executable(firetrackd main.cpp)
target_compile_definitions(firetrackd PRIVATE FIRETRACK_VERSION="${PROJECT_VERSION}")
target_link_libraries(firetrackd PRIVATE firetrack_daemon firetrack_liveview CLI11::CLI11 firetrack_warnings)
