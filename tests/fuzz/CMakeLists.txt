# libFuzzer targets (clang only): the Navtech stream decoder, the CAN consumer decoder, the
# ConfigurationData / Health protobuf decoders, the TOML configuration loader and the capture
# readers (native, pcap/pcapng, .colraw behind CaptureSource).
# Each ctest entry (label fuzz) runs a target for a bounded time from a seed corpus generated
# from the golden vectors (fuzz_seeds; the shipped cfeard.toml for the loader); a crash, hang,
# sanitizer report, failed oracle or (decoders) heap allocation on the decode path fails it.
if(CFEAR_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "CFEAR_FUZZ needs clang (libFuzzer): use the fuzz preset")
  endif()
  set(CFEAR_FUZZ_SECONDS 30 CACHE STRING "Seconds each fuzz ctest entry runs")

  # The decoders, recompiled with coverage instrumentation for libFuzzer.
  get_target_property(_fw_sources cfear_firmware_if SOURCES)
  get_target_property(_fw_dir cfear_firmware_if SOURCE_DIR)
  list(TRANSFORM _fw_sources PREPEND "${_fw_dir}/")
  add_library(cfear_firmware_if_fuzzcov STATIC ${_fw_sources})
  target_include_directories(cfear_firmware_if_fuzzcov PUBLIC ${_fw_dir}/include)
  target_compile_options(cfear_firmware_if_fuzzcov PRIVATE -fsanitize=fuzzer-no-link)
  cfear_warnings(cfear_firmware_if_fuzzcov)

  add_executable(fuzz_seeds fuzz_seeds.cpp)
  target_link_libraries(fuzz_seeds PRIVATE cfear::firmware_if)
  target_include_directories(fuzz_seeds PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  if(TARGET cfear::capture)
    # Capture seeds: the native writer, and tests/capture's pcap/pcapng builder over libpcap.
    pkg_check_modules(PCAP_FUZZ REQUIRED IMPORTED_TARGET libpcap)
    target_link_libraries(fuzz_seeds PRIVATE cfear::capture PkgConfig::PCAP_FUZZ)
    target_compile_definitions(fuzz_seeds PRIVATE CFEAR_FUZZ_CAPTURE_SEEDS=1)
  endif()
  cfear_warnings(fuzz_seeds)
  add_dependencies(tests-fuzz fuzz_seeds)

  set(_corpus ${CMAKE_CURRENT_BINARY_DIR}/corpus)
  add_test(NAME fuzz_seeds COMMAND fuzz_seeds ${_corpus}/seeds)
  set_tests_properties(fuzz_seeds PROPERTIES LABELS fuzz FIXTURES_SETUP cfear_fuzz_seeds)

  # cfear_fuzz_target(<name> LIB <coverage library> SEEDS <seed dir> [ARGS <libFuzzer args>...]):
  # the executable fuzz_<name> from <name>_fuzz.cpp and its ctest entry. New inputs go to a
  # scratch corpus; the seeds, tests/fuzz/{corpus,regressions}/<name> (when present) are
  # read-only input, with dict/<name>.dict. -timeout flags hangs, -rss_limit_mb runaway memory,
  # -error_exitcode makes any finding fail the test.
  function(cfear_fuzz_target name)
    cmake_parse_arguments(F "" "LIB;SEEDS" "ARGS" ${ARGN})
    set(exe fuzz_${name})
    add_executable(${exe} ${name}_fuzz.cpp)
    target_link_libraries(${exe} PRIVATE ${F_LIB})
    target_compile_options(${exe} PRIVATE -fsanitize=fuzzer)
    target_link_options(${exe} PRIVATE -fsanitize=fuzzer)
    cfear_warnings(${exe})
    add_dependencies(tests-fuzz ${exe})
    file(MAKE_DIRECTORY ${_corpus}/${name})  # libFuzzer needs the scratch corpus to exist
    set(extra "")
    foreach(dir corpus regressions)
      if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/${name})
        list(APPEND extra ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/${name})
      endif()
    endforeach()
    set(dict "")
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/dict/${name}.dict)
      set(dict -dict=${CMAKE_CURRENT_SOURCE_DIR}/dict/${name}.dict)
    endif()
    add_test(NAME ${exe}
      COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=1:abort_on_error=0
              $<TARGET_FILE:${exe}> -max_total_time=${CFEAR_FUZZ_SECONDS} -timeout=10 ${F_ARGS}
              -rss_limit_mb=1024 -error_exitcode=1 -timeout_exitcode=1 -print_final_stats=1
              -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/${exe}- ${dict}
              ${_corpus}/${name} ${F_SEEDS} ${extra})
    set_tests_properties(${exe} PROPERTIES LABELS fuzz TIMEOUT 180 FIXTURES_REQUIRED cfear_fuzz_seeds)
  endfunction()

  set(_seeds ${_corpus}/seeds)
  cfear_fuzz_target(navtech_stream LIB cfear_firmware_if_fuzzcov SEEDS ${_seeds}/navtech)
  cfear_fuzz_target(can_consumer LIB cfear_firmware_if_fuzzcov SEEDS ${_seeds}/can)
  cfear_fuzz_target(configuration_data LIB cfear_firmware_if_fuzzcov SEEDS ${_seeds}/configuration_data)
  cfear_fuzz_target(health LIB cfear_firmware_if_fuzzcov SEEDS ${_seeds}/health)

  # The TOML configuration loader (daemon/src/config.cpp over toml++), recompiled with coverage.
  # Seeds: the shipped config/cfeard.toml and the repository corpus (scripts/fuzz-campaign).
  pkg_check_modules(TOMLPP_FUZZ IMPORTED_TARGET tomlplusplus)
  if(TARGET cfear_daemon_config AND TOMLPP_FUZZ_FOUND)
    add_library(cfear_daemon_config_fuzzcov STATIC ${PROJECT_SOURCE_DIR}/daemon/src/config.cpp)
    target_include_directories(cfear_daemon_config_fuzzcov PUBLIC ${PROJECT_SOURCE_DIR}/daemon/include)
    target_link_libraries(cfear_daemon_config_fuzzcov PUBLIC cfear::core cfear_firmware_if_fuzzcov PRIVATE PkgConfig::TOMLPP_FUZZ)
    target_compile_options(cfear_daemon_config_fuzzcov PRIVATE -fsanitize=fuzzer-no-link)
    cfear_warnings(cfear_daemon_config_fuzzcov)
    file(MAKE_DIRECTORY ${_seeds}/config)
    file(COPY ${PROJECT_SOURCE_DIR}/config/cfeard.toml DESTINATION ${_seeds}/config)
    # toml++ parses recursively: -max_len bounds the nesting a short run can build.
    cfear_fuzz_target(config LIB cfear_daemon_config_fuzzcov SEEDS ${_seeds}/config ARGS -max_len=4096)
  endif()

  # The capture readers (drivers/capture: native, pcap/pcapng over libpcap, .colraw, and
  # CaptureSource over them) and the scan assembler they feed, recompiled with coverage; the
  # Colossus decoder is the firmware_if coverage build above. Seeds: <seeds>/capture (fuzz_seeds).
  if(TARGET cfear_capture AND TARGET cfear_assembly)
    set(_cov_sources "")
    set(_cov_includes "")
    foreach(lib cfear_capture cfear_assembly)
      get_target_property(_lib_sources ${lib} SOURCES)
      get_target_property(_lib_dir ${lib} SOURCE_DIR)
      list(TRANSFORM _lib_sources PREPEND "${_lib_dir}/")
      list(APPEND _cov_sources ${_lib_sources})
      list(APPEND _cov_includes ${_lib_dir}/include)
    endforeach()
    add_library(cfear_capture_fuzzcov STATIC ${_cov_sources})
    target_include_directories(cfear_capture_fuzzcov PUBLIC ${_cov_includes})
    target_link_libraries(cfear_capture_fuzzcov PUBLIC cfear::core cfear::datasets cfear_firmware_if_fuzzcov
                          PRIVATE PkgConfig::PCAP_FUZZ)
    target_compile_options(cfear_capture_fuzzcov PRIVATE -fsanitize=fuzzer-no-link)
    cfear_warnings(cfear_capture_fuzzcov)
    cfear_fuzz_target(capture LIB cfear_capture_fuzzcov SEEDS ${_seeds}/capture)
  endif()
endif()
