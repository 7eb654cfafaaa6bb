# Configuration and wiring: builds the other layers' objects from config.
add_library(firetrack_app config.cpp vision_config.cpp)
target_include_directories(firetrack_app PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(firetrack_app PUBLIC firetrack_geometry firetrack_config firetrack_vision PRIVATE firetrack_warnings)
