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
