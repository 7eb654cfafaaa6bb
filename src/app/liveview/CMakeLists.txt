# The read-only live view over HTTP (docs/liveview.md). Its [liveview]
# table is read with the rest of the configuration (firetrack_app); the
# view itself is an observer of the daemon's loop with threads of its own:
# an encoder fed by a one-slot mailbox, and cpp-httplib's server.
find_package(Threads REQUIRED)
add_library(firetrack_liveview_config STATIC liveview_section.cpp)
target_include_directories(firetrack_liveview_config PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(firetrack_liveview_config PUBLIC firetrack_config PRIVATE firetrack_warnings)

add_library(firetrack_liveview STATIC
  access_token.cpp
  cycle_copy.cpp
  frame_encoder.cpp
  http_server.cpp
  latest_view.cpp
  live_view.cpp
  loopback_host.cpp
  overlay.cpp
  page.cpp
  status_json.cpp
  stream_clients.cpp)
target_include_directories(firetrack_liveview PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(firetrack_liveview
  PUBLIC firetrack_daemon firetrack_app firetrack_liveview_config nlohmann_json::nlohmann_json
         opencv_core
  PRIVATE PkgConfig::HTTPLIB opencv_imgproc opencv_imgcodecs spdlog::spdlog Threads::Threads
          firetrack_warnings)
