# Simulator tests: geometry conventions, motion distortion, trajectories, worlds, outputs,
# statistics and calibration against the real scan (skipped without ../shared).
find_package(PNG REQUIRED)

cfear_add_test(test_sim
  SOURCES test_conventions.cpp test_motion_distortion.cpp test_trajectory.cpp test_world.cpp
          test_sequence.cpp test_stats.cpp test_conditions.cpp
  LIBS cfear::sim cfear::datasets PNG::PNG
  LABELS unit)

# Rendering on several threads: a unit test here, and the TSan tree's concurrency label.
cfear_add_test(test_sim_parallel
  SOURCES test_parallel_render.cpp
  LIBS cfear::sim
  LABELS unit concurrency)

# One executable so a missing shared folder skips it as a whole (exit 77).
cfear_add_test(test_sim_calibration
  SOURCES test_calibration.cpp
  LIBS cfear::sim
  LABELS unit
  NO_DISCOVER)

# The estimator on simulated sequences (release build; ~30 s).
if(TARGET cfear::core)
  cfear_add_test(test_sim_estimator
    SOURCES test_estimator_on_sim.cpp
    LIBS cfear::sim cfear::core
    LABELS accuracy
    TIMEOUT 600)
endif()

# The accuracy suite's short form (scripts/accuracy-suite --only): two test-half sequences and
# the real data through the script and its report, as the full campaign runs them (~1 min).
find_package(Python3 COMPONENTS Interpreter)
if(TARGET cfear AND Python3_FOUND)
  add_test(NAME accuracy_suite_short
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/accuracy_suite_short ${PROJECT_SOURCE_DIR} $<TARGET_FILE:cfear>
                   ${CMAKE_CURRENT_BINARY_DIR}/accuracy-short)
  # The guard trips: with almost no returns kept the default loses the drive.
  add_test(NAME accuracy_suite_short_trips
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/accuracy_suite_short ${PROJECT_SOURCE_DIR} $<TARGET_FILE:cfear>
                   ${CMAKE_CURRENT_BINARY_DIR}/accuracy-short-trips filter.z_min=250)
  # The real-data guard on the first registration trips: the replays started mid-drive see only
  # the nearest 15 m, and their first registrations go metres wrong (skipped without ../shared).
  add_test(NAME accuracy_suite_short_trips_first
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/accuracy_suite_short ${PROJECT_SOURCE_DIR} $<TARGET_FILE:cfear>
                   ${CMAKE_CURRENT_BINARY_DIR}/accuracy-short-trips-first first:filter.max_range_m=15)
  set_tests_properties(accuracy_suite_short PROPERTIES LABELS accuracy TIMEOUT 600)
  set_tests_properties(accuracy_suite_short_trips_first PROPERTIES LABELS accuracy TIMEOUT 600
                       PASS_REGULAR_EXPRESSION "FAIL: real Oxford: cfeard's first registrations [0-9.]+ cm exceed"
                       SKIP_REGULAR_EXPRESSION "real data skipped")
  set_tests_properties(accuracy_suite_short_trips PROPERTIES LABELS accuracy TIMEOUT 600
                       PASS_REGULAR_EXPRESSION "FAIL: urban-101: cfeard [0-9.]+ % is not below 0.5 %")
  add_dependencies(tests-accuracy cfear)
endif()
