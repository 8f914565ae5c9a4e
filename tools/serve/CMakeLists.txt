# cfear_serve — `cfear serve` (fake Navtech radar over real TCP) and `cfear record` (native
# captures). Sources: captures (cfear::capture), dataset folders (cfear::datasets) and, when
# the simulator is built, cfear::sim.
if(NOT TARGET cfear::capture OR NOT TARGET cfear::datasets)
  message(STATUS "cfear serve: cfear::capture or cfear::datasets missing, skipped")
  return()
endif()
find_package(CLI11 CONFIG REQUIRED)

add_library(cfear_serve STATIC
  src/packetizer.cpp
  src/radar_health.cpp
  src/fake_radar.cpp
  src/recorder.cpp
  src/stop_signal.cpp
  src/serve_command.cpp
  src/record_command.cpp
)
add_library(cfear::serve ALIAS cfear_serve)
target_include_directories(cfear_serve PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(cfear_serve PUBLIC cfear::capture cfear::datasets cfear::firmware_if CLI11::CLI11)
if(TARGET cfear::sim)
  target_link_libraries(cfear_serve PRIVATE cfear::sim)
  target_compile_definitions(cfear_serve PRIVATE CFEAR_SERVE_HAVE_SIM=1)
endif()
cfear_warnings(cfear_serve)
