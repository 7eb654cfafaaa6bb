# Commissioning: the installation from surveyed markers, the camera's
# intrinsics from chessboard photos, the compensation fitted to test shots.
# Each part its own library.
foreach(part install intrinsics shots)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
