# ccache where it is installed (tools/install-deps.sh installs it): a second
# build of the same sources, in this clone or another one, compiles only
# what changed. base_dir is the source tree, so that the paths ccache hashes
# are relative and a fresh clone elsewhere finds the same entries.
find_program(FIRETRACK_CCACHE ccache)
if(FIRETRACK_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${CMAKE_SOURCE_DIR}
                                  ${FIRETRACK_CCACHE})
endif()
