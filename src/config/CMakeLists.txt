# Schema-checked reading of TOML files (configs and scenarios).
add_library(firetrack_config config_error.cpp toml_reader.cpp)
target_include_directories(firetrack_config PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(firetrack_config PUBLIC tomlplusplus::tomlplusplus PRIVATE firetrack_warnings)
