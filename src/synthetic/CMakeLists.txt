# Synthetic camera frames with known truth (include/firetrack/synthetic/
# synthetic_frames.hpp), for the detectors' tests and benchmarks, and the
# drawing they are made with (drawing.hpp: seeded noise, sub-pixel
# rasterising, flames, sensor effects), which the simulator's renderer
# (src/sim/render) uses too.
add_library(firetrack_synthetic STATIC
  flame_physics.cpp
  flame_shape.cpp
  imaging.cpp
  ir_bodies.cpp
  ir_rendering.cpp
  jet.cpp
  random.cpp
  raster.cpp
  synthetic_frames.cpp
  visible_distractors.cpp
  visible_rendering.cpp
)
target_include_directories(firetrack_synthetic PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(firetrack_synthetic PUBLIC opencv_core opencv_imgproc Eigen3::Eigen PRIVATE firetrack_warnings)
