# Real hardware behind hal/: each driver is its own library in its own
# folder (v4l2 camera, gpio lines and filter switch, CiA 402 axes over
# SocketCAN, Modbus axes), built into firetrack_drivers for app/'s device
# factory.
foreach(driver v4l2 gpio cia402 modbus)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${driver}/CMakeLists.txt)
    add_subdirectory(${driver})
  endif()
endforeach()
