# cfear::assembly — azimuth packets -> whole rotations. One assembler for every path (the
# daemon's odometry thread, CaptureSource for `cfear replay --capture`), so a recording gives
# the same scans, and therefore the same poses, however it is replayed. Pure: no threads, no I/O.
add_library(cfear_assembly src/scan_assembler.cpp)
add_library(cfear::assembly ALIAS cfear_assembly)
target_include_directories(cfear_assembly PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(cfear_assembly PUBLIC cfear::core cfear::firmware_if)
cfear_warnings(cfear_assembly)
