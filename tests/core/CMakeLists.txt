# Unit tests of the CFEAR estimator (cfear::core).
cfear_add_test(test_core
  SOURCES test_filter.cpp test_surface_points.cpp test_motion.cpp test_registration.cpp
          test_odometry.cpp test_bad_input.cpp test_config.cpp test_spatial_grid.cpp
  LIBS cfear::core
  LABELS unit)

cfear_add_test(test_core_real_data
  SOURCES test_real_data.cpp
  LIBS cfear::core
  LABELS unit)

# Its own executable: it replaces the global operator new/delete to count allocations.
cfear_add_test(test_core_zero_alloc
  SOURCES test_zero_alloc.cpp
  LIBS cfear::core
  LABELS unit)

# Smoke run of the benchmark (bench/): runs, prints every stage, JSON parses. No timings checked.
if(TARGET cfear_bench)
  # A cmake -P script bypasses CMAKE_CROSSCOMPILING_EMULATOR, so it is handed over (as a
  # '|'-separated list: a ';' would split the -D argument).
  string(REPLACE ";" "|" bench_emulator "${CMAKE_CROSSCOMPILING_EMULATOR}")
  add_test(NAME cfear_bench_smoke
           COMMAND ${CMAKE_COMMAND} -DBENCH=$<TARGET_FILE:cfear_bench> "-DEMULATOR=${bench_emulator}"
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/bench_smoke.json -P ${CMAKE_CURRENT_SOURCE_DIR}/bench_smoke.cmake)
  set_tests_properties(cfear_bench_smoke PROPERTIES LABELS unit TIMEOUT 120)
  if(TARGET tests-unit)
    add_dependencies(tests-unit cfear_bench)
  endif()
endif()
