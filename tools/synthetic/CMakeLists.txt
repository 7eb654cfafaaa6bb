# Synthetic camera frames with known truth, for the detectors' tests and
# benchmarks, and a tool that writes example frames for the docs.
add_library(firetrack_synthetic STATIC
  flame_shape.cpp
  imaging.cpp
  ir_rendering.cpp
  jet.cpp
  random.cpp
  raster.cpp
  synthetic_frames.cpp
  visible_distractors.cpp
  visible_rendering.cpp
)
target_include_directories(firetrack_synthetic PUBLIC ${PROJECT_SOURCE_DIR}/tools)
target_link_libraries(firetrack_synthetic PUBLIC opencv_core opencv_imgproc PRIVATE firetrack_warnings)

add_executable(firetrack-synthetic-examples make_examples.cpp)
target_link_libraries(firetrack-synthetic-examples PRIVATE firetrack_synthetic opencv_imgcodecs
                                                           firetrack_warnings)
