# cfear_gpio: heartbeat and fault outputs (libgpiod 1.6 C API) and a fake for tests.
pkg_check_modules(GPIOD REQUIRED IMPORTED_TARGET libgpiod)
add_library(cfear_gpio src/gpiod_outputs.cpp)
add_library(cfear::gpio ALIAS cfear_gpio)
target_include_directories(cfear_gpio PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(cfear_gpio PRIVATE PkgConfig::GPIOD)
cfear_warnings(cfear_gpio)
