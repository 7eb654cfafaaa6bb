# The live view: its [liveview] table and its parts by themselves, then the
# whole view on a real Controller stepping the simulated world, against
# httplib clients on loopback.
firetrack_add_test(app_liveview_unit_tests
                   SOURCES liveview_config_test.cpp parts_test.cpp overlay_test.cpp
                   LIBRARIES firetrack_liveview firetrack_config opencv_core opencv_imgproc)
target_include_directories(app_liveview_unit_tests PRIVATE ${PROJECT_SOURCE_DIR}/src/app/liveview)

firetrack_add_test(app_liveview_server_tests SOURCES live_view_test.cpp
                   LIBRARIES firetrack_liveview PkgConfig::HTTPLIB opencv_imgcodecs
                             nlohmann_json::nlohmann_json)
