# daemon: cfear_daemon (threads, rings, supervision, config) and cfeard. Scan assembly is
# cfear::assembly (drivers/assembly), shared with the capture reader.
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
target_link_libraries(cfear_daemon_config PUBLIC cfear::core PRIVATE cfear::firmware_if PkgConfig::TOMLPP)
cfear_warnings(cfear_daemon_config)

# The daemon runtime.
find_package(Threads REQUIRED)
add_library(cfear_daemon
  src/daemon.cpp
  src/ring_feeder.cpp
  src/radar_health.cpp
  src/rx_worker.cpp
  src/capture_rx_worker.cpp
  src/odometry_worker.cpp
  src/output_worker.cpp
  src/events.cpp
  src/notify.cpp
  src/logging.cpp
  src/pose_file.cpp
  src/summary.cpp
)
add_library(cfear::daemon ALIAS cfear_daemon)
target_include_directories(cfear_daemon PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(cfear_daemon
  PUBLIC cfear_daemon_config cfear::assembly cfear_spsc_ring cfear::core cfear::firmware_if
         cfear_can_drivers cfear_gpio cfear_navtech_client cfear::capture Threads::Threads
  PRIVATE spdlog::spdlog PkgConfig::SYSTEMD cfear_version)
cfear_warnings(cfear_daemon)

add_executable(cfeard src/main.cpp)
target_link_libraries(cfeard PRIVATE cfear_daemon spdlog::spdlog cfear_version)
cfear_warnings(cfeard)

add_subdirectory(bench)
