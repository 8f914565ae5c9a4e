#!/usr/bin/env bash
# Configures, builds and runs tests/deploy/cross-probe with toolchains/aarch64-linux-gnu.cmake:
# the cross compilers, the arm64 libraries found through CMake packages and pkg-config, and
# test execution through CMAKE_CROSSCOMPILING_EMULATOR. Skipped (77) when the cross toolchain
# is not installed (scripts/cross-build installs it).
#   check-cross-toolchain.sh SOURCE_DIR WORK_DIR
set -uo pipefail
src=${1:?source dir}; work=${2:?work dir}
for tool in aarch64-linux-gnu-g++ qemu-aarch64-static; do
  command -v "$tool" >/dev/null || { echo "SKIP: $tool not installed (run scripts/cross-build)"; exit 77; }
done
[ -e /usr/lib/aarch64-linux-gnu/pkgconfig/libsystemd.pc ] || { echo "SKIP: arm64 -dev packages not installed (run scripts/cross-build)"; exit 77; }
fail() { echo "FAIL: $*"; exit 1; }
rm -rf "$work"
cmake -S "$src/tests/deploy/cross-probe" -B "$work" -G Ninja \
      -DCMAKE_TOOLCHAIN_FILE="$src/toolchains/aarch64-linux-gnu.cmake" >"$work.configure.log" 2>&1 \
  || { cat "$work.configure.log"; fail "configure with the toolchain"; }
cmake --build "$work" >"$work.build.log" 2>&1 || { cat "$work.build.log"; fail "build"; }
machine=$(readelf -h "$work/probe" | sed -n 's/.*Machine: *//p')
[ "$machine" = AArch64 ] || fail "probe is '$machine', not AArch64"
# No host (x86-64) library in the link: every library found lives in the arm64 directories.
grep -v '^$' "$work/linked-libraries.txt" | tr ';' '\n' | grep -v '^$' | while read -r lib; do
  case "$lib" in
    /usr/lib/aarch64-linux-gnu/* | /lib/aarch64-linux-gnu/*) echo "ok:   arm64 library $lib" ;;
    *) echo "FAIL: library outside the arm64 directories: $lib"; exit 1 ;;
  esac
done || exit 1
readelf -d "$work/probe" | grep -q 'Shared library: \[libsystemd.so.0\]' || fail "probe does not link libsystemd"
ctest --test-dir "$work" --output-on-failure >"$work.ctest.log" 2>&1 || { cat "$work.ctest.log"; fail "probe test under emulation"; }
grep -q '100% tests passed, 0 tests failed out of 1' "$work.ctest.log" || { cat "$work.ctest.log"; fail "expected exactly 1 passing test"; }
echo "check-cross-toolchain: arm64 probe built and passed under $(grep -m1 CFEAR_QEMU_AARCH64: "$work/CMakeCache.txt" | cut -d= -f2)"
