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

  foreach(target navtech_stream can_consumer configuration_data health)
    set(exe fuzz_${target})
    add_executable(${exe} ${target}_fuzz.cpp)
    target_link_libraries(${exe} PRIVATE cfear_firmware_if_fuzzcov)
    target_compile_options(${exe} PRIVATE -fsanitize=fuzzer)
    target_link_options(${exe} PRIVATE -fsanitize=fuzzer)
    cfear_warnings(${exe})
    add_dependencies(tests-fuzz ${exe})
    if(target STREQUAL "navtech_stream")
      set(_seed_dir ${_corpus}/seeds/navtech)
    elseif(target STREQUAL "can_consumer")
      set(_seed_dir ${_corpus}/seeds/can)
    else()
      set(_seed_dir ${_corpus}/seeds/${target})
    endif()
    # The campaign's minimized corpus (scripts/fuzz-campaign --update-corpus) and the inputs of
    # past findings (regressions) are read-only input too, when present, with the dictionary.
    set(_extra "")
    foreach(dir corpus regressions)
      if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/${target})
        list(APPEND _extra ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/${target})
      endif()
    endforeach()
    set(_dict "")
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/dict/${target}.dict)
      set(_dict -dict=${CMAKE_CURRENT_SOURCE_DIR}/dict/${target}.dict)
    endif()
    # New inputs go to a scratch corpus; the seeds are read-only input. -timeout flags hangs,
    # -rss_limit_mb runaway memory, -error_exitcode makes any finding fail the test.
    add_test(NAME ${exe}
      COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=1:abort_on_error=0
              $<TARGET_FILE:${exe}> -max_total_time=${CFEAR_FUZZ_SECONDS} -timeout=10
              -rss_limit_mb=1024 -error_exitcode=1 -timeout_exitcode=1 -print_final_stats=1
              -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/${exe}- ${_dict}
              ${_corpus}/${target} ${_seed_dir} ${_extra})
    set_tests_properties(${exe} PROPERTIES LABELS fuzz TIMEOUT 180
                         FIXTURES_REQUIRED cfear_fuzz_seeds)
  endforeach()
  # libFuzzer needs the scratch corpus directories to exist.
  file(MAKE_DIRECTORY ${_corpus}/navtech_stream ${_corpus}/can_consumer ${_corpus}/configuration_data
       ${_corpus}/health)

  # The TOML configuration loader (daemon/src/config.cpp over toml++), recompiled with coverage.
  # Seeds: the shipped config/cfeard.toml and the repository corpus (scripts/fuzz-campaign).
  pkg_check_modules(TOMLPP_FUZZ IMPORTED_TARGET tomlplusplus)
  if(TARGET cfear_daemon_config AND TOMLPP_FUZZ_FOUND)
    add_library(cfear_daemon_config_fuzzcov STATIC ${PROJECT_SOURCE_DIR}/daemon/src/config.cpp)
    target_include_directories(cfear_daemon_config_fuzzcov PUBLIC ${PROJECT_SOURCE_DIR}/daemon/include)
    target_link_libraries(cfear_daemon_config_fuzzcov PUBLIC cfear::core cfear_firmware_if_fuzzcov PRIVATE PkgConfig::TOMLPP_FUZZ)
    target_compile_options(cfear_daemon_config_fuzzcov PRIVATE -fsanitize=fuzzer-no-link)
    cfear_warnings(cfear_daemon_config_fuzzcov)
    add_executable(fuzz_config config_fuzz.cpp)
    target_link_libraries(fuzz_config PRIVATE cfear_daemon_config_fuzzcov)
    target_compile_options(fuzz_config PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_config PRIVATE -fsanitize=fuzzer)
    cfear_warnings(fuzz_config)
    add_dependencies(tests-fuzz fuzz_config)
    file(MAKE_DIRECTORY ${_corpus}/config ${_corpus}/seeds/config)
    file(COPY ${PROJECT_SOURCE_DIR}/config/cfeard.toml DESTINATION ${_corpus}/seeds/config)
    set(_extra "")
    if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/corpus/config)
      list(APPEND _extra ${CMAKE_CURRENT_SOURCE_DIR}/corpus/config)
    endif()
    if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/regressions/config)
      list(APPEND _extra ${CMAKE_CURRENT_SOURCE_DIR}/regressions/config)
    endif()
    # toml++ parses recursively: -max_len bounds the nesting a short run can build.
    add_test(NAME fuzz_config
      COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=1:abort_on_error=0
              $<TARGET_FILE:fuzz_config> -max_total_time=${CFEAR_FUZZ_SECONDS} -timeout=10 -max_len=4096
              -rss_limit_mb=1024 -error_exitcode=1 -timeout_exitcode=1 -print_final_stats=1
              -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/fuzz_config- -dict=${CMAKE_CURRENT_SOURCE_DIR}/dict/config.dict
              ${_corpus}/config ${_corpus}/seeds/config ${_extra})
    set_tests_properties(fuzz_config PROPERTIES LABELS fuzz TIMEOUT 180)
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
    add_executable(fuzz_capture capture_fuzz.cpp)
    target_link_libraries(fuzz_capture PRIVATE cfear_capture_fuzzcov)
    target_compile_options(fuzz_capture PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_capture PRIVATE -fsanitize=fuzzer)
    cfear_warnings(fuzz_capture)
    add_dependencies(tests-fuzz fuzz_capture)
    file(MAKE_DIRECTORY ${_corpus}/capture)
    set(_extra "")
    foreach(dir corpus regressions)
      if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/capture)
        list(APPEND _extra ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/capture)
      endif()
    endforeach()
    add_test(NAME fuzz_capture
      COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=1:abort_on_error=0
              $<TARGET_FILE:fuzz_capture> -max_total_time=${CFEAR_FUZZ_SECONDS} -timeout=10
              -rss_limit_mb=1024 -error_exitcode=1 -timeout_exitcode=1 -print_final_stats=1
              -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/fuzz_capture- -dict=${CMAKE_CURRENT_SOURCE_DIR}/dict/capture.dict
              ${_corpus}/capture ${_corpus}/seeds/capture ${_extra})
    set_tests_properties(fuzz_capture PROPERTIES LABELS fuzz TIMEOUT 180 FIXTURES_REQUIRED cfear_fuzz_seeds)
  endif()
endif()
