# Hardware-in-loop: user-mode Linux with real SocketCAN (label hil, run in the release tree).
if(NOT TARGET cfear::firmware_if OR NOT TARGET cfear::can_drivers OR NOT TARGET cfear_serve_cli)
  message(STATUS "cfear hil: firmware_if, can drivers or the serve test front end missing, hil tests skipped")
  return()
endif()

cfear_add_test(test_hil_uml
  SOURCES test_hil_uml.cpp
  LIBS cfear::firmware_if cfear::can_drivers
  LABELS hil TIMEOUT 200)
target_compile_definitions(test_hil_uml PRIVATE
  HIL_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  SERVE_CLI="$<TARGET_FILE:cfear_serve_cli>")
add_dependencies(test_hil_uml cfear_serve_cli)
if(TARGET cfeard)
  target_compile_definitions(test_hil_uml PRIVATE CFEARD="$<TARGET_FILE:cfeard>")
  add_dependencies(test_hil_uml cfeard)
else()
  target_compile_definitions(test_hil_uml PRIVATE CFEARD="")
endif()

# Radar health (serve's health fault switches -> cfeard -> vcan0 and STATUS=), inside UML.
if(TARGET cfeard)
  cfear_add_test(test_hil_radar_health
    SOURCES test_hil_radar_health.cpp
    LIBS cfear::firmware_if cfear::can_drivers
    LABELS hil TIMEOUT 460)
  target_compile_definitions(test_hil_radar_health PRIVATE
    HIL_DIR="${CMAKE_CURRENT_SOURCE_DIR}" SERVE_CLI="$<TARGET_FILE:cfear_serve_cli>" CFEARD="$<TARGET_FILE:cfeard>")
  add_dependencies(test_hil_radar_health cfear_serve_cli cfeard)
endif()

# End to end on loopback (no UML): needs cfeard, the daemon config loader, the simulator and eval.
if(TARGET cfeard AND TARGET cfear::sim AND TARGET cfear::eval AND TARGET cfear_daemon_config)
  cfear_add_test(test_e2e_loopback
    SOURCES test_e2e_loopback.cpp
    LIBS cfear::capture cfear::sim cfear::eval cfear_daemon_config cfear::core cfear::firmware_if cfear::can_drivers
    LABELS hil TIMEOUT 180)
  target_compile_definitions(test_e2e_loopback PRIVATE
    HIL_DIR="${CMAKE_CURRENT_SOURCE_DIR}" SERVE_CLI="$<TARGET_FILE:cfear_serve_cli>" CFEARD="$<TARGET_FILE:cfeard>")
  add_dependencies(test_e2e_loopback cfear_serve_cli cfeard)
endif()

# One capture through serve+cfeard (TCP), cfear replay --capture and cfeard's file source:
# identical poses (real-time TCP path, so label hil: the release tree).
if(TARGET cfeard AND TARGET cfear AND TARGET cfear::capture)
  cfear_add_test(test_capture_paths
    SOURCES test_capture_paths.cpp
    LIBS cfear::capture cfear::firmware_if cfear::can_drivers
    LABELS hil TIMEOUT 240)
  target_compile_definitions(test_capture_paths PRIVATE
    HIL_DIR="${CMAKE_CURRENT_SOURCE_DIR}" SERVE_CLI="$<TARGET_FILE:cfear_serve_cli>" CFEARD="$<TARGET_FILE:cfeard>"
    CFEAR_CLI="$<TARGET_FILE:cfear>")
  add_dependencies(test_capture_paths cfear_serve_cli cfeard cfear)
endif()

# The soak (scripts/soak, docs/reliability.md) in two minutes: real cfeard against cfear serve on
# loopback, every fault of the schedule once, the same end checks as the day-long run. Label hil:
# scripts/test runs it in the release tree. soak_guards_trip runs it briefly with bounds the run
# cannot meet and passes only if exactly those checks fail (the guards can fail).
find_package(Python3 COMPONENTS Interpreter)
if(TARGET cfeard AND TARGET cfear AND Python3_FOUND)
  set(_soak ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/soak
      --cfeard $<TARGET_FILE:cfeard> --cfear $<TARGET_FILE:cfear> --work ${CMAKE_CURRENT_BINARY_DIR}/soak-drives)
  add_test(NAME soak_ci COMMAND ${_soak} --duration-s 95 --stint-s 10 --speed 10 --tmpfs-kib 8
           --out ${CMAKE_CURRENT_BINARY_DIR}/soak-ci)
  add_test(NAME soak_guards_trip COMMAND ${_soak} --duration-s 20 --stint-s 10 --speed 10 --warmup-s 6 --tmpfs-kib 4
           --rss-bound-kib -1 --pose-jump-m 0.001 --log-lines-per-hour 10
           --expect-fail rss,poses,log-volume --out ${CMAKE_CURRENT_BINARY_DIR}/soak-guards)
  # Both render the same cached drives into soak-drives: not at the same time.
  set_tests_properties(soak_ci soak_guards_trip PROPERTIES LABELS hil TIMEOUT 200 RESOURCE_LOCK cfear_soak)
  add_dependencies(tests-hil cfeard cfear)
endif()
