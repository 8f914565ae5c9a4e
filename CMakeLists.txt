cmake_minimum_required(VERSION 3.25)
project(cfeard VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Real-time CFEAR radar odometry daemon")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(CFEAR_WERROR "Treat warnings as errors" OFF)
set(CFEAR_SANITIZE "" CACHE STRING "Sanitizers: empty, \"address;undefined\" or \"thread\"")
option(CFEAR_BUILD_TESTS "Build the test suite" ON)
option(CFEAR_FUZZ "Build libFuzzer targets (needs clang)" OFF)

include(cmake/warnings.cmake)
include(cmake/sanitizers.cmake)
include(cmake/version.cmake)
include(GNUInstallDirs)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)

# Libraries, bottom of the dependency graph first.
foreach(part firmware_if core drivers daemon tools bench)
  add_subdirectory(${part})
endforeach()

if(CFEAR_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

include(cmake/install.cmake OPTIONAL)
