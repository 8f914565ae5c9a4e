# Cross build for 64-bit ARM Debian (arm64) on an amd64 Debian host, multiarch style: no sysroot.
# The cross compilers come from crossbuild-essential-arm64; the target's libraries and headers
# are Debian's own :arm64 packages (libspdlog-dev:arm64, …), which install next to the host's:
#   libraries    /usr/lib/aarch64-linux-gnu, /lib/aarch64-linux-gnu
#   headers      /usr/include (shared, arch-independent) + /usr/include/aarch64-linux-gnu
#   pkg-config   /usr/lib/aarch64-linux-gnu/pkgconfig + /usr/share/pkgconfig
# Test executables run on the host through qemu-user (CMAKE_CROSSCOMPILING_EMULATOR), with
# /usr/aarch64-linux-gnu as the dynamic loader's prefix (where libc6-arm64-cross puts ld-linux).
# Used by the `aarch64` preset (CMakePresets.json) and scripts/cross-build.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CFEAR_TRIPLET aarch64-linux-gnu)

set(CMAKE_C_COMPILER ${CFEAR_TRIPLET}-gcc)
set(CMAKE_CXX_COMPILER ${CFEAR_TRIPLET}-g++)
set(CMAKE_LIBRARY_ARCHITECTURE ${CFEAR_TRIPLET})

# Search the target's multiarch directories for libraries, the shared /usr tree for headers and
# CMake package files (Eigen3Config.cmake, Catch2Config.cmake are architecture-independent), and
# the host for programs (pkg-config, python, …).
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)
# With no sysroot the "root" is / itself; ONLY then means: only paths under the multiarch
# library directories below, never the host's /usr/lib/x86_64-linux-gnu.
set(CMAKE_FIND_ROOT_PATH /)
set(CMAKE_LIBRARY_PATH /usr/lib/${CFEAR_TRIPLET} /lib/${CFEAR_TRIPLET})
set(CMAKE_IGNORE_PATH /usr/lib/x86_64-linux-gnu /lib/x86_64-linux-gnu)

# The arm64 pkg-config: Debian's <triplet>-pkg-config wrapper (package pkg-config or
# pkgconf) sets PKG_CONFIG_LIBDIR to the target's directories. Without the wrapper, point the
# host pkg-config at them directly so host .pc files can never leak into the target build.
find_program(CFEAR_CROSS_PKG_CONFIG NAMES ${CFEAR_TRIPLET}-pkg-config)
if(CFEAR_CROSS_PKG_CONFIG)
  set(PKG_CONFIG_EXECUTABLE ${CFEAR_CROSS_PKG_CONFIG} CACHE FILEPATH "arm64 pkg-config")
else()
  set(ENV{PKG_CONFIG_LIBDIR} "/usr/lib/${CFEAR_TRIPLET}/pkgconfig:/usr/share/pkgconfig")
  set(ENV{PKG_CONFIG_PATH} "")
endif()

# Run target executables (tests, catch_discover_tests' --list-test-names) under qemu-user.
# The prefix (-L) must hold the same glibc the binaries were linked against: the dynamic
# loader and libc.so are one build and share private interfaces. We link against the
# multiarch libc6:arm64 in /usr/lib/aarch64-linux-gnu, whose loader is /lib/ld-linux-aarch64.so.1,
# so the prefix is /. Pointing it at libc6-arm64-cross (/usr/aarch64-linux-gnu, an older glibc
# build) mixes that loader with the multiarch libraries, and pthread_create then hangs.
find_program(CFEAR_QEMU_AARCH64 NAMES qemu-aarch64-static qemu-aarch64)
if(CFEAR_QEMU_AARCH64)
  if(EXISTS /lib/ld-linux-aarch64.so.1)
    set(CMAKE_CROSSCOMPILING_EMULATOR ${CFEAR_QEMU_AARCH64} -L /)
  else()
    set(CMAKE_CROSSCOMPILING_EMULATOR ${CFEAR_QEMU_AARCH64} -L /usr/${CFEAR_TRIPLET})
  endif()
endif()
