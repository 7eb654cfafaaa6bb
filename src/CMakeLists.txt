add_subdirectory(geometry)
add_subdirectory(config)
add_subdirectory(app)
add_subdirectory(vision)
