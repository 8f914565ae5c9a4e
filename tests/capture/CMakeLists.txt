# Capture formats, pcap reassembly, CaptureSource, `cfear serve` / `cfear record`.
pkg_check_modules(PCAP_TEST REQUIRED IMPORTED_TARGET libpcap)

cfear_add_test(test_capture_formats
  SOURCES test_native_capture.cpp test_tcp_reassembler.cpp test_pcap_reader.cpp
  LIBS cfear::capture PkgConfig::PCAP_TEST
  LABELS unit)
