# Daemon tests: ring, config, assembler, threads (label concurrency), end-to-end over loopback.
find_package(Threads REQUIRED)
cfear_add_test(daemon_spsc_ring_test SOURCES spsc_ring_test.cpp LIBS cfear_spsc_ring Threads::Threads
               LABELS concurrency TIMEOUT 120)
cfear_add_test(daemon_config_test SOURCES config_test.cpp LIBS cfear_daemon_config LABELS unit)
cfear_add_test(daemon_scan_assembler_test SOURCES scan_assembler_test.cpp LIBS cfear::assembly LABELS unit)
cfear_add_test(daemon_e2e_test SOURCES daemon_e2e_test.cpp
               LIBS cfear_daemon cfear::firmware_if cfear::core Threads::Threads
               LABELS concurrency TIMEOUT 300)
cfear_add_test(daemon_rx_batching_test SOURCES rx_batching_test.cpp
               LIBS cfear_daemon cfear::firmware_if cfear::core Threads::Threads
               LABELS concurrency TIMEOUT 120)
cfear_add_test(daemon_radar_health_test SOURCES daemon_radar_health_test.cpp
               LIBS cfear_daemon cfear::firmware_if cfear::core Threads::Threads
               LABELS concurrency TIMEOUT 300)
cfear_add_test(daemon_supervision_test SOURCES daemon_supervision_test.cpp
               LIBS cfear_daemon cfear::firmware_if cfear::core Threads::Threads
               LABELS concurrency TIMEOUT 300)
cfear_add_test(cfeard_process_test SOURCES cfeard_process_test.cpp
               LIBS cfear::firmware_if cfear_can_drivers cfear_daemon Threads::Threads
               LABELS integration TIMEOUT 120)
target_compile_definitions(cfeard_process_test PRIVATE CFEARD_PATH="$<TARGET_FILE:cfeard>")
add_dependencies(cfeard_process_test cfeard)
cfear_add_test(daemon_events_test SOURCES events_test.cpp LIBS cfear_daemon LABELS unit)

# The file source as a real process, against `cfear replay --capture` (needs the capture
# library and the cfear tool).
if(TARGET cfear::capture AND TARGET cfear)
  pkg_check_modules(PCAP_DAEMON_TEST REQUIRED IMPORTED_TARGET libpcap)
  cfear_add_test(cfeard_capture_test SOURCES cfeard_capture_test.cpp
                 LIBS cfear::capture cfear::firmware_if PkgConfig::PCAP_DAEMON_TEST
                 LABELS integration TIMEOUT 300)
  target_compile_definitions(cfeard_capture_test PRIVATE CFEARD_PATH="$<TARGET_FILE:cfeard>"
                             CFEAR_CLI="$<TARGET_FILE:cfear>")
  add_dependencies(cfeard_capture_test cfeard cfear)
endif()
if(TARGET cfear::capture)
  cfear_add_test(daemon_file_source_test SOURCES daemon_file_source_test.cpp
                 LIBS cfear_daemon cfear::capture cfear::assembly cfear::firmware_if cfear::core Threads::Threads
                 LABELS concurrency TIMEOUT 300)
endif()
cfear_add_test(daemon_pose_file_test SOURCES pose_file_test.cpp LIBS cfear_daemon LABELS unit)
