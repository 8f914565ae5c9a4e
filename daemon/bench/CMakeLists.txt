# Daemon benchmarks (not tests, not built by default): `cmake --build <dir> --target daemon-bench`,
# then run daemon/bench/cfeard_latency_bench $<TARGET_FILE:cfeard> [seconds] [preset] [--oxford DIR ...]
# (scripts/latency-bench wraps it). The dense sequence is packetized by cfear serve's Packetizer
# (tools/serve is configured after daemon/, its target name resolves at generate time).
add_executable(cfeard_latency_bench EXCLUDE_FROM_ALL latency_bench.cpp)
target_include_directories(cfeard_latency_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/daemon)
target_link_libraries(cfeard_latency_bench PRIVATE cfear_daemon cfear::firmware_if cfear::datasets cfear_serve
                      Threads::Threads)
cfear_warnings(cfeard_latency_bench)

add_executable(spsc_ring_bench EXCLUDE_FROM_ALL spsc_ring_bench.cpp)
target_link_libraries(spsc_ring_bench PRIVATE cfear_spsc_ring Threads::Threads)
cfear_warnings(spsc_ring_bench)

add_custom_target(daemon-bench DEPENDS cfeard cfeard_latency_bench spsc_ring_bench)
