#!/usr/bin/env bash
# Installs firetrack's build and test dependencies from Debian 12 packages.
# Idempotent: when every package is already installed it changes nothing and
# does not touch the network.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git clang-format ccache
  libopencv-dev libeigen3-dev
  libgpiod-dev libmodbus-dev libsystemd-dev
  libtomlplusplus-dev libspdlog-dev libcli11-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libcpp-httplib-dev chromium chromium-driver
  # The unit's and the Debian package's tests (tests/systemd, tests/package):
  # systemd-analyze and systemd-sysusers; fakeroot where they run as non-root.
  systemd fakeroot
  # The fuzz targets (tools/fuzz-ci.sh, docs/fuzzing.md): clang 14, its
  # libFuzzer and sanitizer runtimes, llvm-symbolizer for crash reports.
  clang-14 libclang-rt-14-dev llvm-14
)

missing=()
for package in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$package" 2>/dev/null || true)
  [[ "$status" == "install ok installed" ]] || missing+=("$package")
done

if [[ ${#missing[@]} -eq 0 ]]; then
  echo "install-deps: all ${#packages[@]} packages already installed"
  exit 0
fi

if [[ $(id -u) -ne 0 ]]; then
  sudo_cmd=(sudo)
else
  sudo_cmd=()
fi

echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -q
"${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
