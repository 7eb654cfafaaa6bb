# What the simulated camera sees: the world's truth projected through the
# true camera (sim::TrueCamera: its own pose, OpenCV's lens), drawn with the
# synthetic generator's rasteriser and flames.
add_library(firetrack_sim_render STATIC
  camera_chain.cpp
  camera_view.cpp
  ground_rendering.cpp
  ground_texture.cpp
  ir_sources.cpp
  jet_drawing.cpp
  scene_light.cpp
  scene_objects.cpp
  scene_renderer.cpp
  sensor_noise.cpp
  steam_drawing.cpp
  true_camera.cpp
)
target_include_directories(firetrack_sim_render PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(firetrack_sim_render
  PUBLIC firetrack_geometry opencv_core opencv_imgproc opencv_calib3d opencv_imgcodecs
  PRIVATE firetrack_synthetic firetrack_warnings)
# The per-pixel ray casting is branch-free; without trapping maths (the
# renderer never looks at floating-point exceptions) the compiler may turn
# its selects into vector code.
set_source_files_properties(ground_rendering.cpp PROPERTIES COMPILE_OPTIONS -fno-trapping-math)
