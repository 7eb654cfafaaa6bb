# Each driver tested through its seam (a fake device, a socketpair, a pty),
# plus tests labelled `hardware` that skip where the device is absent.
foreach(driver v4l2 gpio cia402 modbus)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${driver}/CMakeLists.txt)
    add_subdirectory(${driver})
  endif()
endforeach()
