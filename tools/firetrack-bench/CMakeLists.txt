add_executable(firetrack-bench main.cpp geometry_bench.cpp)
target_link_libraries(firetrack-bench PRIVATE firetrack_app benchmark::benchmark firetrack_warnings)
