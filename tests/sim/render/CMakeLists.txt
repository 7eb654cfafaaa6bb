# The simulator's renderer, checked through the detectors it feeds.
firetrack_add_test(sim_render_test
  SOURCES scene_renderer_test.cpp
  LIBRARIES firetrack_sim_render firetrack_vision
)
