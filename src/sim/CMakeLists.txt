# The simulator: the world's truth (robot, camera, water jet, fires), its
# rendering, and simulated devices behind the same hal/ interfaces the
# drivers implement.
add_subdirectory(scenario)
add_subdirectory(render)
add_subdirectory(physics)

add_library(firetrack_sim STATIC bench_devices.cpp frame_drops.cpp sim_axis.cpp sim_filter.cpp
                          sim_water.cpp sim_world.cpp still_jet_frame.cpp
                          physics/fire.cpp physics/fire_cells.cpp physics/fire_water.cpp
                          physics/steam_plume.cpp physics/wet_ground.cpp)
target_include_directories(firetrack_sim PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(firetrack_sim PUBLIC firetrack_geometry firetrack_scenario firetrack_sim_render
                                    PRIVATE firetrack_sim_physics firetrack_warnings)
