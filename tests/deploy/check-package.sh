#!/usr/bin/env bash
# Builds the Debian package from a build tree with cpack and checks it the way dpkg sees it.
#
#   check-package.sh BUILD_DIR SOURCE_DIR VERSION DEB_ARCH LIB_TRIPLET SANITIZED(0|1) WORK_DIR
#
#  1. cpack -G DEB makes exactly cfeard_<VERSION>_<DEB_ARCH>.deb
#  2. dpkg-deb --contents: every file is in the layout (/usr/bin/cfeard, /usr/bin/cfear,
#     /etc/cfeard/cfeard.toml, /lib/systemd/system/cfeard.service, /usr/share/cfeard/*,
#     /usr/share/doc/cfeard/*), all of those are there, owned by root, binaries 0755; the
#     copyright file names one machine-readable licence (LICENSE's); and
#     `DESTDIR=… cmake --install` produces the same files
#  3. dpkg-deb --info: name, version, architecture; conffiles = the config; maintainer scripts
#     present, executable and valid sh
#  4. Depends: names the Debian package of every shared library the binaries need (found
#     independently with dpkg -S), every entry is installed here at a satisfying version, and no
#     sanitizer runtime unless SANITIZED=1
#  5. (as root) dpkg -i into a scratch root with the maintainer scripts really run
#     (--force-script-chrootless, DPKG_ROOT): user and group created, service enabled, files in
#     place, installed unit verifies against the installed binary, the installed cfeard accepts
#     the installed config; an edited conffile survives reinstallation; purge removes everything
#     but the user.
set -uo pipefail
build=${1:?build dir}; src=${2:?source dir}; version=${3:?version}; arch=${4:?deb arch}
triplet=${5:?lib triplet}; sanitized=${6:?0|1}; work=${7:?work dir}
here=$(cd "$(dirname "$0")" && pwd)

failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
ok() { echo "ok:   $*"; }
finish() { ((failures == 0)) || { echo "check-package: $failures failure(s)"; exit 1; }; }

rm -rf "$work" && mkdir -p "$work"

# --- 1. build --------------------------------------------------------------------------------
if ! cpack -G DEB --config "$build/CPackConfig.cmake" -B "$work/out" >"$work/cpack.log" 2>&1; then
  cat "$work/cpack.log"; echo "FAIL: cpack"; exit 1
fi
debs=("$work"/out/*.deb)
deb="$work/out/cfeard_${version}_${arch}.deb"
if [ "${#debs[@]}" -ne 1 ] || [ ! -f "$deb" ]; then
  ls -l "$work/out"; echo "FAIL: expected exactly $(basename "$deb")"; exit 1
fi
ok "built $(basename "$deb") ($(stat -c %s "$deb") bytes)"

# --- 2. contents -----------------------------------------------------------------------------
dpkg-deb --contents "$deb" >"$work/contents" || { echo "FAIL: dpkg-deb --contents"; exit 1; }
required=(./usr/bin/cfeard ./usr/bin/cfear ./etc/cfeard/cfeard.toml ./lib/systemd/system/cfeard.service
          ./usr/share/cfeard/cfear.dbc ./usr/share/doc/cfeard/operating.md ./usr/share/doc/cfeard/copyright)
for f in "${required[@]}"; do
  grep -qE " $f\$" "$work/contents" || fail "missing from the package: $f"
done
# Allowed: those files, anything under the two share/ folders, and their parent directories.
while read -r mode owner _ _ _ path; do
  case "$path" in
    ./ | ./etc/ | ./etc/cfeard/ | ./lib/ | ./lib/systemd/ | ./lib/systemd/system/ | ./usr/ | ./usr/bin/ \
    | ./usr/share/ | ./usr/share/doc/) [[ $mode == d* ]] || fail "not a directory: $path" ;;
    ./usr/bin/cfeard | ./usr/bin/cfear) [ "$mode" = "-rwxr-xr-x" ] || fail "$path mode $mode" ;;
    ./etc/cfeard/cfeard.toml | ./lib/systemd/system/cfeard.service) [ "$mode" = "-rw-r--r--" ] || fail "$path mode $mode" ;;
    ./usr/share/cfeard/* | ./usr/share/doc/cfeard/*) [[ $mode != *x* || $mode == d* ]] || fail "$path executable ($mode)" ;;
    *) fail "file outside the layout: $path" ;;
  esac
  [ "$owner" = "root/root" ] || fail "$path owned by $owner"
done <"$work/contents"
ok "layout: $(grep -vc '/$' "$work/contents") files, $(grep -c '/$' "$work/contents") directories"
# The copyright file grants a licence in machine-readable form, and it is the one in LICENSE.
dpkg-deb --fsys-tarfile "$deb" | tar -xO ./usr/share/doc/cfeard/copyright >"$work/copyright" \
  || fail "cannot read the packaged copyright file"
licence=$(sed -n 's/^License: *//p' "$work/copyright" | sort -u)
if [ "$licence" = "Apache-2.0" ] && grep -q "Apache License" "$src/LICENSE"; then
  ok "copyright: License: $licence (machine-readable), matches LICENSE"
else
  fail "copyright: expected one licence, Apache-2.0, matching LICENSE; found '${licence}'"
fi

# `cmake --install` (staged with DESTDIR) lays out exactly what the package contains.
DESTDIR="$work/stage" cmake --install "$build" --component cfeard >"$work/install.log" 2>&1 \
  || { cat "$work/install.log"; fail "cmake --install"; }
(cd "$work/stage" && find . -type f | sort) >"$work/installed-files"
grep -v '/$' "$work/contents" | awk '{ print $6 }' | sort >"$work/package-files"
if diff "$work/installed-files" "$work/package-files" >"$work/layout.diff"; then
  ok "cmake --install layout = package layout"
else
  fail "cmake --install and the package differ:"; cat "$work/layout.diff"
fi

# --- 3. control ------------------------------------------------------------------------------
field() { dpkg-deb --field "$deb" "$1"; }
[ "$(field Package)" = cfeard ] || fail "Package: $(field Package)"
[ "$(field Version)" = "$version" ] || fail "Version: $(field Version), expected $version"
[ "$(field Architecture)" = "$arch" ] || fail "Architecture: $(field Architecture), expected $arch"
dpkg-deb --info "$deb" >"$work/info"
mkdir -p "$work/control" && dpkg-deb --control "$deb" "$work/control"
[ "$(cat "$work/control/conffiles" 2>/dev/null)" = /etc/cfeard/cfeard.toml ] \
  || fail "conffiles is not exactly /etc/cfeard/cfeard.toml: $(cat "$work/control/conffiles" 2>/dev/null)"
for s in postinst prerm postrm; do
  [ -x "$work/control/$s" ] || { fail "maintainer script $s missing or not executable"; continue; }
  sh -n "$work/control/$s" || fail "maintainer script $s is not valid sh"
  cmp -s "$work/control/$s" "$src/packaging/$s" || fail "$s differs from packaging/$s"
done
grep -q 'useradd' "$work/control/postinst" || fail "postinst does not create the user"
ok "control: $(field Package) $(field Version) $(field Architecture), conffiles, postinst/prerm/postrm"

# --- 4. dependencies -------------------------------------------------------------------------
depends=$(field Depends)
echo "Depends: $depends"
# Package names in Depends, one per line (versions and alternatives' separators removed).
names_in_depends() { tr ',|' '\n' <<<"$depends" | sed 's/(.*)//; s/^ *//; s/ *$//' | grep -v '^$'; }
mkdir -p "$work/x" && dpkg-deb -x "$deb" "$work/x"
# Each NEEDED library of the packaged binaries -> the package that ships it (independently of
# dpkg-shlibdeps, which CPack used to write Depends).
for bin in "$work/x/usr/bin/cfeard" "$work/x/usr/bin/cfear"; do
  readelf -d "$bin" | sed -n 's/.*Shared library: \[\(.*\)\]/\1/p'   # reads foreign-arch ELF too
done | sort -u >"$work/needed"
[ -s "$work/needed" ] || fail "found no NEEDED libraries in the binaries"
while read -r lib; do
  path=""
  for d in "/lib/$triplet" "/usr/lib/$triplet" /lib /usr/lib; do
    [ -e "$d/$lib" ] && { path="$d/$lib"; break; }
  done
  [ -n "$path" ] || { fail "library $lib not found on this machine"; continue; }
  owner=$(dpkg -S "$path" 2>/dev/null || dpkg -S "$(readlink -f "$path")" 2>/dev/null)
  pkgfull=${owner%%: *}   # e.g. libspdlog1.10:amd64
  pkgfull=${pkgfull%%,*}
  pkg=${pkgfull%%:*}
  [ -n "$pkg" ] || { fail "no package owns $path"; continue; }
  # Depends may name the package or a virtual package it Provides (libspdlog1.10 provides
  # libspdlog1.10-fmt9, the name its shlibs file gives).
  provides=$(dpkg-query -W -f='${Provides}' "$pkgfull" 2>/dev/null | tr ',' '\n' | sed 's/(.*)//; s/^ *//; s/ *$//')
  found=""
  for name in "$pkg" $provides; do
    names_in_depends | grep -qxF "$name" && { found=$name; break; }
  done
  if [ -n "$found" ]; then
    ok "needs $lib -> $pkg, in Depends${found:+ as $found}"
  else
    fail "needs $lib (package $pkg) but Depends names neither it nor what it provides ($provides)"
  fi
done <"$work/needed"
# Every Depends entry (first alternative) is a real, installed package at a satisfying version.
IFS=',' read -ra entries <<<"$depends"
for e in "${entries[@]}"; do
  e=${e%%|*}; e=$(xargs <<<"$e")
  name=${e%% *}
  rel=$(sed -n 's/.*(\([<>=]*\) *\([^)]*\)).*/\1 \2/p' <<<"$e")
  have=$(dpkg-query -W -f='${Version}' "$name" 2>/dev/null || dpkg-query -W -f='${Version}' "$name:$arch" 2>/dev/null)
  if [ -z "$have" ]; then
    # A virtual package: some installed package of this architecture provides it.
    provider=$(dpkg-query -W -f='${Package}:${Architecture} ${Provides}\n' 2>/dev/null \
               | grep -E ":($arch|all) (.*, )?$name( |,|$)" | head -n1 | cut -d' ' -f1)
    [ -n "$provider" ] || { fail "Depends names $name: neither installed nor provided here"; continue; }
    ok "Depends $e: virtual, provided by $provider"
    continue
  fi
  if [ -n "$rel" ]; then
    op=${rel%% *}; ver=${rel#* }
    case "$op" in '>=') dop=ge ;; '<=') dop=le ;; '>>') dop=gt ;; '<<') dop=lt ;; '=') dop=eq ;; *) dop=ge ;; esac
    dpkg --compare-versions "$have" "$dop" "$ver" || fail "Depends $e, but $name $have is installed"
  fi
done
if ((sanitized == 0)); then
  grep -qE 'libasan|libubsan|libtsan' <<<"$depends" && fail "sanitizer runtime in Depends of an unsanitized build"
else
  echo "note: sanitizer build, so Depends also names the sanitizer runtimes"
fi
for d in libc6 libstdc++6 libsystemd0 passwd; do
  names_in_depends | grep -qxF "$d" || fail "Depends lacks $d"
done

# --- 5. install into a scratch root ----------------------------------------------------------
if [ "$(id -u)" -ne 0 ]; then
  finish
  echo "check-package: checks 1-4 passed; SKIPPED the scratch dpkg -i (needs root for useradd --prefix)"
  exit 77
fi
root="$work/root"
mkdir -p "$root/etc" "$root/var/lib/dpkg/info" "$root/var/lib/dpkg/updates" "$root/var/lib/dpkg/triggers"
touch "$root/var/lib/dpkg/status"
printf 'root:x:0:0:root:/root:/bin/bash\n' >"$root/etc/passwd"
printf 'root:x:0:\n' >"$root/etc/group"
printf 'root:*::0:99999:7:::\n' >"$root/etc/shadow"
printf 'root:*::\n' >"$root/etc/gshadow"
# Dependencies are checked above against this machine; the scratch root has no package database.
dpkg_s=(dpkg --instdir="$root" --admindir="$root/var/lib/dpkg" --force-script-chrootless
        --force-depends --force-not-root --force-architecture)
host_before=$(grep -c '^cfeard:' /etc/passwd; ls /etc/systemd/system/*/cfeard.service 2>/dev/null)
"${dpkg_s[@]}" -i "$deb" >"$work/dpkg-i.log" 2>&1 || { cat "$work/dpkg-i.log"; fail "dpkg -i into the scratch root"; finish; }
status=$(dpkg-query --admindir="$root/var/lib/dpkg" -W -f='${Status}' cfeard)
[ "$status" = "install ok installed" ] || fail "dpkg status after install: $status"
userline=$(grep '^cfeard:' "$root/etc/passwd")
IFS=: read -r _ _ uid gid _ home shell <<<"$userline"
[ -n "$userline" ] || fail "postinst did not create user cfeard"
[ -n "$userline" ] && { ((uid > 0 && uid < 1000)) || fail "uid $uid is not a system uid"; }
[ "$shell" = /usr/sbin/nologin ] || fail "user shell is '$shell'"
[ "$home" = /var/lib/cfeard ] || fail "user home is '$home'"
grep -q "^cfeard:x:$gid:" "$root/etc/group" || fail "group cfeard ($gid) missing"
link="$root/etc/systemd/system/multi-user.target.wants/cfeard.service"
[ "$(readlink "$link")" = /lib/systemd/system/cfeard.service ] || fail "service not enabled (no $link)"
cmp -s "$root/lib/systemd/system/cfeard.service" "$src/systemd/cfeard.service" \
  || fail "installed unit differs from systemd/cfeard.service"
bash "$here/check-unit.sh" verify "$root/lib/systemd/system/cfeard.service" "$root/usr/bin/cfeard" \
  || fail "installed unit does not verify against the installed binary"
# The packaged daemon accepts the packaged configuration (on the target, through the emulator).
if [ "$arch" = "$(dpkg --print-architecture)" ] || [ -n "${CFEAR_EMULATOR:-}" ]; then
  # shellcheck disable=SC2086  # the emulator command is several words
  if ${CFEAR_EMULATOR:-} "$root/usr/bin/cfeard" --check-config "$root/etc/cfeard/cfeard.toml" >"$work/check-config.log" 2>&1; then
    ok "installed cfeard --check-config accepts the installed cfeard.toml"
  else
    cat "$work/check-config.log"; fail "installed cfeard rejects the installed config"
  fi
fi
host_after=$(grep -c '^cfeard:' /etc/passwd; ls /etc/systemd/system/*/cfeard.service 2>/dev/null)
[ "$host_before" = "$host_after" ] || fail "installing into the scratch root changed this machine's users or units"
ok "scratch install: user cfeard uid $uid, enabled, unit verified"

# An operator's edit of the conffile survives reinstallation (dpkg keeps the modified conffile).
echo "# operator edit" >>"$root/etc/cfeard/cfeard.toml"
"${dpkg_s[@]}" --force-confold -i "$deb" >"$work/dpkg-re.log" 2>&1 || { cat "$work/dpkg-re.log"; fail "reinstall"; }
tail -n1 "$root/etc/cfeard/cfeard.toml" | grep -qx '# operator edit' || fail "reinstall overwrote the edited conffile"
[ "$(grep -c '^cfeard:' "$root/etc/passwd")" -eq 1 ] || fail "reinstall created a second cfeard user"

# Purge: files, conffile, state and the enablement go; the user stays (see packaging/postrm).
mkdir -p "$root/var/lib/cfeard" && touch "$root/var/lib/cfeard/recording.pcap"
"${dpkg_s[@]}" --purge cfeard >"$work/dpkg-purge.log" 2>&1 || { cat "$work/dpkg-purge.log"; fail "purge"; }
left=$(cd "$root" && find . \( -path ./var/lib/dpkg -prune \) -o \( -type f -o -type l \) -print \
       | grep -vE '^\./etc/(passwd|group|shadow|gshadow)-?$')
[ -z "$left" ] || fail "purge left files: $left"
grep -q '^cfeard:' "$root/etc/passwd" || fail "purge removed the user (it should stay)"
ok "reinstall kept the edited conffile; purge removed files, state and enablement"

finish
echo "check-package: $(basename "$deb") passed"
