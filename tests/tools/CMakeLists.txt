# Tests of the dataset readers (drivers/datasets), the evaluation library (tools/eval) and the
# `cfear` command line (tools/cfear). Fixtures are written by the tests into temp folders.
find_package(PNG REQUIRED)

cfear_add_test(test_dataset_readers
  SOURCES test_oxford_reader.cpp test_polar_readers.cpp test_ground_truth_readers.cpp
  LIBS cfear::datasets PNG::PNG
  LABELS unit)
target_include_directories(test_dataset_readers PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
