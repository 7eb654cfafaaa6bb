# The commissioning parts, each tested on its own.
foreach(part install intrinsics shots)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()

# The compensation's problems in words (src/app/calibration).
firetrack_add_test(calibration_compensation_messages_test SOURCES compensation_messages_test.cpp
                   LIBRARIES firetrack_app)
