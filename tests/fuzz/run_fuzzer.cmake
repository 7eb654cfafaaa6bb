# The fuzz.<name>.run test: a short libFuzzer run. New inputs go to WORK,
# emptied first so that every run starts from the checked-in seeds and
# regressions, which libFuzzer only reads: the source tree is never written.
# A crash, leak, timeout or memory blow-up fails the test, its input left
# in WORK/../artifacts/ (the path is in the output).
#   cmake -DFUZZER=... -DWORK=... -DSEEDS=... -DREGRESSIONS=... -DSECONDS=... -P run_fuzzer.cmake
get_filename_component(artifacts ${WORK}/../artifacts ABSOLUTE)
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK} ${artifacts})
set(corpora ${WORK} ${SEEDS})
if(IS_DIRECTORY ${REGRESSIONS})
  list(APPEND corpora ${REGRESSIONS})
endif()
get_filename_component(name ${FUZZER} NAME)
execute_process(
  COMMAND ${FUZZER} -max_total_time=${SECONDS} -rss_limit_mb=2048 -timeout=5
          -print_final_stats=1 -artifact_prefix=${artifacts}/${name}- ${corpora}
  RESULT_VARIABLE result)
if(NOT result EQUAL 0)
  message(FATAL_ERROR "${name} found a problem (exit ${result}); its input is in ${artifacts}")
endif()
