# cfear::firmware_if — wire contracts: Navtech Colossus messages and the cfeard CAN message set.
# Pure encode/decode: no I/O, no allocation after construction, no exceptions on decode paths,
# no dependencies.
add_library(cfear_firmware_if
  src/navtech/protocol.cpp
  src/navtech/messages.cpp
  src/navtech/encode.cpp
  src/navtech/stream_decoder.cpp
  src/navtech/configuration_data.cpp
  src/navtech/health.cpp
  src/protobuf/wire.cpp
  src/can/crc8.cpp
  src/can/frame.cpp
  src/can/messages.cpp
  src/can/packer.cpp
  src/can/consumer.cpp
)
add_library(cfear::firmware_if ALIAS cfear_firmware_if)
target_include_directories(cfear_firmware_if PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_compile_features(cfear_firmware_if PUBLIC cxx_std_20)
set_target_properties(cfear_firmware_if PROPERTIES POSITION_INDEPENDENT_CODE ON)
cfear_warnings(cfear_firmware_if)

# The published CAN contract, for tools and tests that read it.
set(CFEAR_DBC_FILE ${CMAKE_CURRENT_SOURCE_DIR}/can/cfear.dbc CACHE INTERNAL "cfeard CAN database")
