# Every dependency comes from a Debian 12 package; tools/install-deps.sh
# installs them all. A missing one stops configuration with the package name.
find_package(PkgConfig)

function(firetrack_missing what debian_package)
  message(FATAL_ERROR
    "firetrack: ${what} was not found. Install the Debian package '${debian_package}' "
    "(tools/install-deps.sh installs every dependency).")
endfunction()

macro(firetrack_find_package name debian_package)
  find_package(${name} ${ARGN} QUIET)
  if(NOT ${name}_FOUND)
    firetrack_missing(${name} ${debian_package})
  endif()
endmacro()

macro(firetrack_pkg_check prefix module debian_package)
  if(NOT PKG_CONFIG_FOUND)
    firetrack_missing(pkg-config pkg-config)
  endif()
  pkg_check_modules(${prefix} QUIET IMPORTED_TARGET ${module})
  if(NOT ${prefix}_FOUND)
    firetrack_missing(${module} ${debian_package})
  endif()
endmacro()

firetrack_find_package(Eigen3 libeigen3-dev 3.4 NO_MODULE)
firetrack_find_package(OpenCV libopencv-dev 4.6 COMPONENTS core imgproc imgcodecs calib3d videoio)
firetrack_find_package(tomlplusplus libtomlplusplus-dev)
firetrack_find_package(spdlog libspdlog-dev)
firetrack_find_package(CLI11 libcli11-dev)
firetrack_find_package(nlohmann_json nlohmann-json3-dev 3.11)
firetrack_pkg_check(GPIODCXX libgpiodcxx>=1.6 libgpiod-dev)
firetrack_pkg_check(MODBUS libmodbus>=3.1 libmodbus-dev)
firetrack_pkg_check(SYSTEMD libsystemd libsystemd-dev)
# cpp-httplib (the live view): Debian ships it as a library with a
# pkg-config file, whose flags turn on its OpenSSL, zlib and brotli parts.
firetrack_pkg_check(HTTPLIB cpp-httplib>=0.11 libcpp-httplib-dev)

if(FIRETRACK_BUILD_TESTS)
  firetrack_find_package(GTest "libgtest-dev and libgmock-dev")
endif()
if(FIRETRACK_BUILD_BENCHMARKS)
  firetrack_find_package(benchmark libbenchmark-dev)
endif()
