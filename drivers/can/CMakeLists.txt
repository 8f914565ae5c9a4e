# cfear_can_drivers: CAN sinks (SocketCAN CAN_RAW, candump log file).
add_library(cfear_can_drivers
  src/sink.cpp
  src/candump.cpp
  src/socketcan.cpp
)
add_library(cfear::can_drivers ALIAS cfear_can_drivers)
target_include_directories(cfear_can_drivers PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
if(TARGET cfear::firmware_if)
  target_link_libraries(cfear_can_drivers PUBLIC cfear::firmware_if)
else()  # firmware_if not built yet: its headers are enough for the frame type
  target_include_directories(cfear_can_drivers PUBLIC ${PROJECT_SOURCE_DIR}/firmware_if/include)
endif()
cfear_warnings(cfear_can_drivers)
