# Capture formats, pcap reassembly, CaptureSource, `cfear serve` / `cfear record`.
if(NOT TARGET cfear::capture)
  return()
endif()
pkg_check_modules(PCAP_TEST REQUIRED IMPORTED_TARGET libpcap)

cfear_add_test(test_capture_formats
  SOURCES test_native_capture.cpp test_tcp_reassembler.cpp test_pcap_reader.cpp
  LIBS cfear::capture PkgConfig::PCAP_TEST
  LABELS unit)

cfear_add_test(test_capture_source
  SOURCES test_capture_source.cpp
  LIBS cfear::capture cfear::firmware_if PkgConfig::PCAP_TEST
  LABELS unit)

if(TARGET cfear::serve)
  cfear_add_test(test_fake_radar
    SOURCES test_fake_radar.cpp
    LIBS cfear::serve cfear::firmware_if
    LABELS integration TIMEOUT 60)
endif()
