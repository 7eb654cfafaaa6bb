#!/usr/bin/env bash
# Builds the Debian package with tools/package.sh and checks it as dpkg sees
# it: the name and version, the files, the conffile, the Depends line against
# what the programs link, the maintainer scripts; then installs, removes and
# purges it in a scratch root (dpkg --root, the scripts run outside a chroot
# with DPKG_ROOT set), never on this system, and runs systemd-analyze verify
# on the installed unit. Arguments: the source tree, project(VERSION), a
# scratch folder (emptied first).
set -euo pipefail
source_dir="$1"
version="$2"
scratch="$3"

fail() {
  echo "package test: $*" >&2
  exit 1
}
for tool in dpkg dpkg-deb systemd-analyze systemd-sysusers objdump ldd; do
  command -v "$tool" >/dev/null || fail "$tool is missing (CI has it; the test cannot check the package without it)"
done
# dpkg installs files owned by root: as another user, under fakeroot.
if [[ $(id -u) -eq 0 ]]; then
  as_root=(dpkg)
else
  command -v fakeroot >/dev/null || fail "not root and fakeroot is missing (tools/install-deps.sh installs it)"
  as_root=(fakeroot dpkg --force-not-root)
fi

# What this system has before: the test must leave it as it was.
host_status_before="$(dpkg-query -W -f='${Status}' firetrack 2>/dev/null || true)"
host_user_before="$(getent passwd firetrack || true)"

deb="$("$source_dir/tools/package.sh" | tail -n 1)"
[[ "$(basename "$deb")" == "firetrack_${version}_amd64.deb" ]] ||
  fail "tools/package.sh printed $deb, not firetrack_${version}_amd64.deb"
[[ -f "$deb" ]] || fail "$deb does not exist"

rm -rf "$scratch"
mkdir -p "$scratch/control" "$scratch/data"
dpkg-deb -e "$deb" "$scratch/control"
dpkg-deb -x "$deb" "$scratch/data"
contents="$(dpkg-deb --contents "$deb")"

field() { dpkg-deb -f "$deb" "$1"; }
[[ "$(field Package)" == firetrack ]] || fail "Package is '$(field Package)'"
[[ "$(field Version)" == "$version" ]] || fail "Version is '$(field Version)', project(VERSION) is $version"
[[ "$(field Architecture)" == amd64 ]] || fail "Architecture is '$(field Architecture)'"

# The files: the programs and nothing else in /usr/bin, the unit, the user,
# the udev rule, the configuration, the docs; nothing in /var (the daemon's
# state is its own); everything owned by root.
for path in usr/bin/firetrackd usr/bin/firetrack-sim usr/bin/firetrack-detect usr/bin/firetrack-calibrate \
  usr/lib/systemd/system/firetrackd.service usr/lib/sysusers.d/firetrack.conf \
  usr/lib/udev/rules.d/99-firetrack.rules etc/firetrack/firetrack.toml \
  usr/share/doc/firetrack/daemon.md usr/share/doc/firetrack/packaging.md \
  usr/share/doc/firetrack/examples/sim.toml; do
  grep -q " \./$path\$" <<<"$contents" || fail "the package lacks /$path; dpkg-deb --contents:
$contents"
done
programs="$(cd "$scratch/data/usr/bin" && printf '%s ' *)"
[[ "$programs" == "firetrack-calibrate firetrack-detect firetrack-sim firetrackd " ]] ||
  fail "/usr/bin holds '$programs', not exactly the four programs"
! grep -q ' \./var/' <<<"$contents" || fail "the package ships files under /var"
not_root="$(awk '$2 != "root/root"' <<<"$contents")"
[[ -z "$not_root" ]] || fail "files not owned by root/root:
$not_root"

# Every file under /etc is a conffile, and the conffiles are those files.
etc_files="$(awk '$1 !~ /^d/ {print $6}' <<<"$contents" | sed -n 's|^\./etc/|/etc/|p' | sort)"
conffiles="$(sort "$scratch/control/conffiles" 2>/dev/null || true)"
[[ "$conffiles" == "/etc/firetrack/firetrack.toml" && "$etc_files" == "$conffiles" ]] ||
  fail "conffiles are '$conffiles', files under /etc are '$etc_files'"

# Depends names the package of every library a program links directly.
depends="$(field Depends)"
[[ "$depends" != *-dev* ]] || fail "Depends names a -dev package: $depends"
# The package names alone, one a line: "libc6 (>= 2.34), libfmt9" gives
# libc6 and libfmt9.
depends_names="$(tr ',|' '\n' <<<"$depends" | awk 'NF {print $1}')"
# Each library once: its path as ldd resolves it, then all owners in one
# dpkg-query (the database has either /lib or /usr/lib, merged /usr aliases).
declare -A linked_by
for program in "$scratch"/data/usr/bin/*; do
  resolved="$(ldd "$program")"
  for library in $(objdump -p "$program" | awk '$1 == "NEEDED" {print $2}'); do
    path="$(awk -v name="$library" '$1 == name {print $3}' <<<"$resolved")"
    [[ -n "$path" ]] || fail "$(basename "$program") links $library, which ldd does not find"
    linked_by["$(readlink -f "$path")"]+="$(basename "$program") "
  done
done
owners="$(for path in "${!linked_by[@]}"; do
  printf '%s\n' "$path" "${path/#\/usr\/lib\//\/lib\/}"
done | xargs dpkg-query -S 2>/dev/null || true)"
for path in "${!linked_by[@]}"; do
  package="$(awk -v a="$path" -v b="${path/#\/usr\/lib\//\/lib\/}" \
    '{split($1, name, ":")} $2 == a || $2 == b {print name[1]; exit}' <<<"$owners")"
  [[ -n "$package" ]] || fail "no Debian package owns $path (linked by ${linked_by[$path]})"
  # By its name or by a name it provides (libspdlog1.10 provides the
  # libspdlog1.10-fmt9 its shlibs file asks for).
  provides="$(dpkg-query -W -f='${Provides}' "$package" | tr ',' '\n' | awk 'NF {print $1}')"
  grep -Fxq -f <(printf '%s\n' "$package" "$provides" | awk NF) <<<"$depends_names" ||
    fail "${linked_by[$path]}link $path from $package, which Depends lacks: $depends"
done

# No maintainer script enables or starts the service.
for script in postinst prerm postrm; do
  [[ -x "$scratch/control/$script" ]] || fail "the package has no executable $script"
  ! grep -Eq 'systemctl +(enable|start|restart|reenable|preset)|deb-systemd-(helper +enable|invoke +start)' \
    "$scratch/control/$script" || fail "$script enables or starts the service"
done

# Install into a scratch root: an empty dpkg database and Debian's base
# users and groups, as a new system has them.
root="$scratch/root"
mkdir -p "$root/var/lib/dpkg/info" "$root/var/lib/dpkg/updates" "$root/var/lib/dpkg/triggers" "$root/etc"
touch "$root/var/lib/dpkg/status" "$root/var/lib/dpkg/available"
cp /usr/share/base-passwd/passwd.master "$root/etc/passwd"
cp /usr/share/base-passwd/group.master "$root/etc/group"
in_root() {
  # The runtime libraries are not in the scratch root: dependencies are
  # checked above, against this system.
  "${as_root[@]}" --root="$root" --log="$scratch/dpkg.log" --force-script-chrootless --force-depends "$@"
}
in_root --install "$deb" >"$scratch/install.log" 2>&1 || fail "dpkg --install failed:
$(cat "$scratch/install.log")"

for path in usr/bin/firetrackd usr/bin/firetrack-calibrate; do
  [[ -x "$root/$path" ]] || fail "installed, /$path is not an executable"
done
[[ -f "$root/etc/firetrack/firetrack.toml" ]] || fail "installed, /etc/firetrack/firetrack.toml is missing"
# The user of the sysusers.d file, in its groups; home /var/lib/firetrack,
# which only the service's StateDirectory creates.
user_line="$(grep '^firetrack:' "$root/etc/passwd" || true)"
[[ "$user_line" == firetrack:x:*:*:*:/var/lib/firetrack:* ]] ||
  fail "installation did not create the firetrack user (passwd: '$user_line'):
$(cat "$scratch/install.log")"
for group in video gpio dialout; do
  grep -Eq "^$group:[^:]*:[0-9]+:(.*,)?firetrack(,|$)" "$root/etc/group" ||
    fail "firetrack is not in the group $group: $(grep "^$group:" "$root/etc/group" || echo none)"
done
[[ ! -e "$root/var/lib/firetrack" ]] || fail "installation created /var/lib/firetrack"
enabled="$(find "$root/etc/systemd" -name 'firetrackd*' 2>/dev/null || true)"
[[ -z "$enabled" ]] || fail "installation enabled the service: $enabled"
dpkg --root="$root" --status firetrack | grep -q '^ /etc/firetrack/firetrack.toml [0-9a-f]\{32\}$' ||
  fail "dpkg does not list /etc/firetrack/firetrack.toml as a conffile once installed"

# systemd's own check of the unit as installed, its programs resolved in
# the scratch root; the targets it names are this system's, copied to the
# root's /lib/systemd/system (the package uses /usr/lib/systemd/system).
mkdir -p "$root/lib/systemd"
cp -a /usr/lib/systemd/system "$root/lib/systemd/system"
unit=/usr/lib/systemd/system/firetrackd.service
if ! verify="$(systemd-analyze verify --root="$root" "$root$unit" 2>&1)" ||
  grep -q firetrackd <<<"$verify"; then
  fail "systemd-analyze verify of the installed $unit:
$verify"
fi

# Remove: the programs go; the configuration, the state and the user stay.
# Purge: the configuration goes; the state and the user still stay.
mkdir -p "$root/var/lib/firetrack/incidents"
echo '{}' >"$root/var/lib/firetrack/incidents/summary.json"
in_root --remove firetrack >>"$scratch/install.log" 2>&1 || fail "dpkg --remove failed:
$(cat "$scratch/install.log")"
[[ ! -e "$root/usr/bin/firetrackd" ]] || fail "removed, /usr/bin/firetrackd is still there"
[[ -f "$root/etc/firetrack/firetrack.toml" ]] || fail "removing took /etc/firetrack/firetrack.toml"
[[ -f "$root/var/lib/firetrack/incidents/summary.json" ]] || fail "removing took /var/lib/firetrack"
in_root --purge firetrack >>"$scratch/install.log" 2>&1 || fail "dpkg --purge failed:
$(cat "$scratch/install.log")"
[[ ! -e "$root/etc/firetrack/firetrack.toml" ]] || fail "purged, /etc/firetrack/firetrack.toml is still there"
[[ -f "$root/var/lib/firetrack/incidents/summary.json" ]] || fail "purging took /var/lib/firetrack"
grep -q '^firetrack:' "$root/etc/passwd" || fail "purging removed the firetrack user"

[[ "$(dpkg-query -W -f='${Status}' firetrack 2>/dev/null || true)" == "$host_status_before" ]] ||
  fail "this system's dpkg database changed for firetrack"
[[ "$(getent passwd firetrack || true)" == "$host_user_before" ]] || fail "this system's firetrack user changed"
echo "package test: $deb ($(stat -c %s "$deb") bytes) checked; Depends: $depends"
