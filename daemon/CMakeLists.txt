# daemon: cfear_daemon (threads, rings, scan assembly, supervision, config) and cfeard.
find_package(spdlog REQUIRED)
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)
pkg_check_modules(SYSTEMD REQUIRED IMPORTED_TARGET libsystemd)

# Header-only SPSC ring, usable without the rest of the daemon.
add_library(cfear_spsc_ring INTERFACE)
target_include_directories(cfear_spsc_ring INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)

add_library(cfear_daemon_config src/config.cpp)
target_include_directories(cfear_daemon_config PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(cfear_daemon_config PUBLIC cfear::core PRIVATE PkgConfig::TOMLPP)
cfear_warnings(cfear_daemon_config)

# Scan assembly (pure: no threads, no I/O), so it can be tested on its own.
add_library(cfear_scan_assembler src/scan_assembler.cpp)
target_include_directories(cfear_scan_assembler PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(cfear_scan_assembler PUBLIC cfear::core)
cfear_warnings(cfear_scan_assembler)
