add_executable(firetrack-bench main.cpp geometry_bench.cpp vision_bench.cpp sim_bench.cpp
                               sim_water_bench.cpp incident_bench.cpp cycle_bench.cpp
                               jet_learning_bench.cpp)
target_compile_definitions(firetrack-bench PRIVATE FIRETRACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(firetrack-bench PRIVATE firetrack_app firetrack_harness firetrack_vision firetrack_synthetic firetrack_sim_render firetrack_sim_physics benchmark::benchmark
                                              firetrack_warnings)
