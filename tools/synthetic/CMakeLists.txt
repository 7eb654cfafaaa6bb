# Writes example synthetic frames for the docs (the frames: src/synthetic).
add_executable(firetrack-synthetic-examples make_examples.cpp)
target_link_libraries(firetrack-synthetic-examples PRIVATE firetrack_synthetic opencv_imgcodecs
                                                           firetrack_warnings)
