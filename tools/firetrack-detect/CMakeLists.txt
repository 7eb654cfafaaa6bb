add_executable(firetrack-detect main.cpp annotation.cpp evaluate.cpp evaluate_reference.cpp
                                flame_evaluate.cpp truth_csv.cpp)
target_include_directories(firetrack-detect PRIVATE ${PROJECT_SOURCE_DIR}/tools)
target_link_libraries(firetrack-detect PRIVATE firetrack_vision firetrack_control firetrack_sim opencv_imgcodecs opencv_videoio CLI11::CLI11
                                               nlohmann_json::nlohmann_json firetrack_warnings)
