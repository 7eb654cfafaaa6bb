# The simulator's renderer, checked through the detectors it feeds.
firetrack_add_test(sim_render_test
  SOURCES scene_renderer_test.cpp ir_sources_test.cpp
  LIBRARIES firetrack_sim_render firetrack_vision
)

# The still frames of firetrack-detect evaluate, the footprint splash and
# the camera chain.
firetrack_add_test(sim_still_jet_frame_test
  SOURCES still_jet_frame_test.cpp
  LIBRARIES firetrack_sim
)

# The light the visible frames are exposed by: day, dusk, night, the fires'
# own light and the IR illuminator.
firetrack_add_test(sim_scene_light_test
  SOURCES scene_light_test.cpp
  LIBRARIES firetrack_sim_render
)
