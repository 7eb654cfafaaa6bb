add_subdirectory(firetrack-calibrate)
if(FIRETRACK_BUILD_BENCHMARKS)
  add_subdirectory(firetrack-bench)
endif()
