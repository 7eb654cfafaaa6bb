add_executable(firetrack-bench main.cpp geometry_bench.cpp vision_bench.cpp sim_bench.cpp)
target_link_libraries(firetrack-bench PRIVATE firetrack_app firetrack_vision firetrack_synthetic firetrack_sim_render benchmark::benchmark
                                              firetrack_warnings)
