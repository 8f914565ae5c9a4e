# A small project built with toolchains/aarch64-linux-gnu.cmake by the test
# "deploy: aarch64 toolchain probe": it finds every library cfeard uses the way cfeard's own
# CMakeLists do, links them into one arm64 executable and runs it with ctest, which goes through
# CMAKE_CROSSCOMPILING_EMULATOR. Plain main() rather than Catch2: Catch2's main alone costs ~17 s
# of compile time, and the full cross build (scripts/cross-build) runs the real Catch2 tests
# through the same emulator. Not part of the main build.
cmake_minimum_required(VERSION 3.25)
project(cfear_cross_probe CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
find_package(spdlog REQUIRED)
find_package(PNG REQUIRED)
find_package(Threads REQUIRED)
pkg_check_modules(SYSTEMD REQUIRED IMPORTED_TARGET libsystemd)
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)
pkg_check_modules(GPIOD REQUIRED IMPORTED_TARGET libgpiod)
pkg_check_modules(PCAP REQUIRED IMPORTED_TARGET libpcap)
find_package(Catch2 2 REQUIRED)  # found from the host's arch-independent copy (not linked here)
enable_testing()
add_executable(probe probe.cpp)
target_link_libraries(probe PRIVATE Eigen3::Eigen spdlog::spdlog PkgConfig::SYSTEMD
                      PkgConfig::TOMLPP PkgConfig::GPIOD PkgConfig::PCAP PNG::PNG Threads::Threads)
add_test(NAME probe COMMAND probe)
# For the test script: every library file the probe links.
file(GENERATE OUTPUT ${CMAKE_BINARY_DIR}/linked-libraries.txt CONTENT
     "$<TARGET_PROPERTY:spdlog::spdlog,LOCATION>\n${SYSTEMD_LINK_LIBRARIES}\n${TOMLPP_LINK_LIBRARIES}\n${GPIOD_LINK_LIBRARIES}\n${PCAP_LINK_LIBRARIES}\n${PNG_LIBRARIES}\n")
