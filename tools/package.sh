#!/usr/bin/env bash
# The Debian package: builds the release preset (tools/build.sh: dependencies,
# configure, build), then CPack DEB makes firetrack_<version>_amd64.deb in
# build/release/package/ from what `cmake --install` installs (packaging/,
# docs/packaging.md). Prints the .deb's path last. Running it again remakes
# the same package from the same build.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="$("$here/tools/build.sh" release)"
package_dir="$build_dir/package"
# project(VERSION), as packaging/CMakeLists.txt gave it to CPack.
version="$(sed -n 's/^set(CPACK_PACKAGE_VERSION "\(.*\)")$/\1/p' "$build_dir/CPackConfig.cmake")"
deb="$package_dir/firetrack_${version}_$(dpkg --print-architecture).deb"

mkdir -p "$package_dir"
rm -f "$deb"
cpack --config "$build_dir/CPackConfig.cmake" -B "$package_dir" >&2
[[ -f "$deb" ]] || { echo "package: cpack did not make $deb" >&2; exit 1; }
echo "$deb"
