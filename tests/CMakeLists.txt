# Test suite: Catch2 v2 (Debian's header-only `catch2`), one ctest entry per TEST_CASE.
find_package(Catch2 2 REQUIRED)
include(Catch)

# Where the shared reference data lives; tests that need it skip (exit 77) when absent.
set(CFEAR_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH "shared/ folder with real radar data")

add_library(cfear_catch_main STATIC support/catch_main.cpp)
target_link_libraries(cfear_catch_main PUBLIC Catch2::Catch2)
target_include_directories(cfear_catch_main PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(cfear_catch_main PUBLIC
  CFEAR_SHARED_DIR="${CFEAR_SHARED_DIR}"
  CFEAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  CFEAR_BINARY_DIR="${PROJECT_BINARY_DIR}")

# cfear_add_test(<name> SOURCES … [LIBS …] [LABELS …] [TIMEOUT s] [NO_DISCOVER])
# Builds a Catch2 executable and registers each TEST_CASE with ctest. The main() in
# support/catch_main.cpp turns "needs shared data that is absent" into exit code 77, which
# ctest reports as skipped (NO_DISCOVER registers the executable as one test for that).
function(cfear_add_test name)
  cmake_parse_arguments(T "NO_DISCOVER" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE cfear_catch_main ${T_LIBS})
  cfear_warnings(${name})
  # Umbrella targets (tests-concurrency, tests-fuzz, …) let scripts/test build one label only.
  foreach(label IN LISTS T_LABELS)
    if(NOT TARGET tests-${label})
      add_custom_target(tests-${label})
    endif()
    add_dependencies(tests-${label} ${name})
  endforeach()
  # catch_discover_tests forwards PROPERTIES unquoted: several labels need an escaped list.
  string(REPLACE ";" "\\;" labels "${T_LABELS}")
  if(T_NO_DISCOVER)
    add_test(NAME ${name} COMMAND ${name})
    set_tests_properties(${name} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT ${T_TIMEOUT}
                         LABELS "${T_LABELS}")
  else()
    catch_discover_tests(${name} TEST_PREFIX "${name}: "
      PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT ${T_TIMEOUT} LABELS "${labels}")
  endif()
endfunction()

foreach(label concurrency fuzz accuracy hil)
  add_custom_target(tests-${label})
endforeach()

foreach(area core firmware_if fuzz sim tools drivers daemon capture deploy hil)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
