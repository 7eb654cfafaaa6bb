# Configuration keys described once (standard library only, for any layer
# that describes its own struct), and their schema-checked reading from TOML
# files (configs and scenarios); toml++ stays inside the reader.
add_library(firetrack_config_keys STATIC config_keys.cpp)
target_include_directories(firetrack_config_keys PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(firetrack_config_keys PRIVATE firetrack_warnings)

add_library(firetrack_config config_error.cpp read_keys.cpp toml_reader.cpp)
target_include_directories(firetrack_config PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(firetrack_config PUBLIC firetrack_config_keys
                                       PRIVATE tomlplusplus::tomlplusplus firetrack_warnings)
