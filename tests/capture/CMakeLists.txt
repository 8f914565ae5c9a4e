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
  cfear_add_test(test_serve_health
    SOURCES test_serve_health.cpp
    LIBS cfear::serve cfear::firmware_if
    LABELS integration TIMEOUT 60)
  cfear_add_test(test_fake_radar_soak_faults
    SOURCES test_fake_radar_soak_faults.cpp
    LIBS cfear::serve cfear::firmware_if
    LABELS integration TIMEOUT 60)

  # The serve/record commands as a child process (signals, exit codes).
  add_executable(cfear_serve_cli serve_cli_main.cpp)
  target_link_libraries(cfear_serve_cli PRIVATE cfear::serve)
  cfear_warnings(cfear_serve_cli)
  cfear_add_test(test_record
    SOURCES test_record.cpp
    LIBS cfear::serve cfear::capture cfear::firmware_if
    LABELS integration TIMEOUT 60)
  target_compile_definitions(test_record PRIVATE SERVE_CLI="$<TARGET_FILE:cfear_serve_cli>")
  add_dependencies(test_record cfear_serve_cli)

  # tcpdump on lo (root): one ctest entry so that "no tcpdump / not root" is reported skipped.
  cfear_add_test(test_tcpdump_capture
    SOURCES test_tcpdump_capture.cpp
    LIBS cfear::serve cfear::capture cfear::firmware_if
    LABELS integration TIMEOUT 60 NO_DISCOVER)
endif()
