# cfear::capture — capture files: the native format `cfear record` writes, tcpdump pcap/pcapng
# (TCP reassembly through libpcap), Navtech .colraw; and CaptureSource, a RadarSource over any
# of them that decodes the Colossus stream with firmware_if.
pkg_check_modules(PCAP REQUIRED IMPORTED_TARGET libpcap)
if(NOT TARGET cfear::firmware_if OR NOT TARGET cfear::datasets OR NOT TARGET cfear::assembly)
  message(STATUS "cfear capture: cfear::firmware_if, cfear::datasets or cfear::assembly not defined yet, capture library skipped")
  return()
endif()

add_library(cfear_capture
  src/native_writer.cpp
  src/native_reader.cpp
  src/tcp_reassembler.cpp
  src/pcap_reader.cpp
  src/colraw_reader.cpp
  src/capture_format.cpp
  src/capture_source.cpp
)
add_library(cfear::capture ALIAS cfear_capture)
target_include_directories(cfear_capture PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
)
target_link_libraries(cfear_capture PUBLIC cfear::core cfear::datasets cfear::assembly cfear::firmware_if PRIVATE PkgConfig::PCAP)
cfear_warnings(cfear_capture)
