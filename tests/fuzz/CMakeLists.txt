# Fuzz targets (docs/fuzzing.md). Each <name>_fuzz.cpp defines
# LLVMFuzzerTestOneInput and is built twice:
#  - in every build, against replay_main.cpp: the test fuzz.<name>.replay
#    feeds it corpus/<name>/ and regressions/<name>/ once (GCC included);
#  - with FIRETRACK_BUILD_FUZZERS (the `fuzz` preset: clang, libFuzzer,
#    ASan + UBSan), against libFuzzer: the test fuzz.<name>.run fuzzes for
#    FIRETRACK_FUZZ_SECONDS over a corpus folder in the build tree.
# Both are labelled `fuzz`; the target `fuzzers` builds them all and only
# what they link, for CI.
if(FIRETRACK_BUILD_FUZZERS)
  set(FIRETRACK_FUZZ_SECONDS 15 CACHE STRING "Seconds each fuzz.<name>.run test fuzzes")
  add_custom_target(fuzzers)
  # For crash reports with file and line.
  find_program(FIRETRACK_LLVM_SYMBOLIZER NAMES llvm-symbolizer-14 llvm-symbolizer
               PATHS /usr/lib/llvm-14/bin)
endif()

# firetrack_add_fuzz_target(NAME LIBRARIES lib... [INCLUDES dir...])
function(firetrack_add_fuzz_target name)
  cmake_parse_arguments(ARG "" "" "LIBRARIES;INCLUDES" ${ARGN})
  set(source ${CMAKE_CURRENT_SOURCE_DIR}/${name}_fuzz.cpp)
  set(seeds ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  set(regressions ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})

  add_executable(fuzz_${name}_replay replay_main.cpp ${source})
  target_link_libraries(fuzz_${name}_replay PRIVATE ${ARG_LIBRARIES} firetrack_warnings)
  target_include_directories(fuzz_${name}_replay PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${ARG_INCLUDES})
  add_test(NAME fuzz.${name}.replay COMMAND fuzz_${name}_replay ${seeds} ${regressions})
  set_tests_properties(fuzz.${name}.replay PROPERTIES LABELS fuzz TIMEOUT 60)
  add_dependencies(sanitizer_pass fuzz_${name}_replay)

  if(FIRETRACK_BUILD_FUZZERS)
    add_executable(fuzz_${name} ${source})
    target_link_libraries(fuzz_${name} PRIVATE ${ARG_LIBRARIES} firetrack_warnings)
    target_include_directories(fuzz_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${ARG_INCLUDES})
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    add_dependencies(fuzzers fuzz_${name} fuzz_${name}_replay)
    add_test(NAME fuzz.${name}.run
             COMMAND ${CMAKE_COMMAND} -DFUZZER=$<TARGET_FILE:fuzz_${name}>
                     -DWORK=${CMAKE_CURRENT_BINARY_DIR}/work/${name}
                     -DSEEDS=${seeds} -DREGRESSIONS=${regressions}
                     -DSECONDS=${FIRETRACK_FUZZ_SECONDS}
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.cmake)
    math(EXPR timeout "${FIRETRACK_FUZZ_SECONDS} + 120")
    set_tests_properties(fuzz.${name}.run PROPERTIES LABELS fuzz TIMEOUT ${timeout})
    if(FIRETRACK_LLVM_SYMBOLIZER)
      set_tests_properties(fuzz.${name}.replay fuzz.${name}.run PROPERTIES
                           ENVIRONMENT "ASAN_SYMBOLIZER_PATH=${FIRETRACK_LLVM_SYMBOLIZER}")
    endif()
  endif()
endfunction()

firetrack_add_fuzz_target(config LIBRARIES firetrack_app)
firetrack_add_fuzz_target(scenario LIBRARIES firetrack_scenario)
firetrack_add_fuzz_target(bms_request LIBRARIES firetrack_bms PkgConfig::MODBUS
                          INCLUDES ${PROJECT_SOURCE_DIR}/src/app/bms)
firetrack_add_fuzz_target(can_frames LIBRARIES firetrack_driver_cia402)
firetrack_add_fuzz_target(v4l2_frames LIBRARIES firetrack_driver_v4l2 opencv_core
                          INCLUDES ${PROJECT_SOURCE_DIR}/src/drivers/v4l2)
firetrack_add_fuzz_target(flame_detector LIBRARIES firetrack_vision)
firetrack_add_fuzz_target(landing_detector LIBRARIES firetrack_vision)
