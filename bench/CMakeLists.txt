# cfear-bench: the CFEAR pipeline over synthetic Oxford-size scans (400 x 3768), one core,
# per-stage median and p99. A benchmark, not a test: its smoke run in tests/core has no
# timing assertions.
add_executable(cfear_bench cfear_bench.cpp)
set_target_properties(cfear_bench PROPERTIES OUTPUT_NAME cfear-bench)
target_include_directories(cfear_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/core)
target_link_libraries(cfear_bench PRIVATE cfear::core)
cfear_warnings(cfear_bench)
