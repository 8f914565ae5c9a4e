# cfear_version: the release (project VERSION) and the source revision, in a generated header so
# `cfeard --version`, `cfear --version` and cfeard's start-up log say what is running. The
# revision is `git describe --always --dirty` of the source tree ("unknown" outside a git
# checkout, e.g. a source tarball), read again at every build by cmake/write_version.cmake: the
# header changes, and its users recompile, only when the revision does.
find_package(Git QUIET)
set(_cfear_version_header ${CMAKE_BINARY_DIR}/generated/cfear/version.hpp)
set(_cfear_version_args
    -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DTEMPLATE=${CMAKE_CURRENT_LIST_DIR}/templates/version.hpp.in
    -DOUTPUT=${_cfear_version_header} -DPROJECT_VERSION=${PROJECT_VERSION}
    -DCMAKE_BUILD_TYPE=${CMAKE_BUILD_TYPE} -DGIT_EXECUTABLE=${GIT_EXECUTABLE})
# Once now, so the header exists for the first build's dependency scan.
execute_process(COMMAND ${CMAKE_COMMAND} ${_cfear_version_args} -P ${CMAKE_CURRENT_LIST_DIR}/write_version.cmake)
add_custom_target(cfear_version_header
                  COMMAND ${CMAKE_COMMAND} ${_cfear_version_args} -P ${CMAKE_CURRENT_LIST_DIR}/write_version.cmake
                  BYPRODUCTS ${_cfear_version_header}
                  COMMENT "Source revision for the version header" VERBATIM)
add_library(cfear_version INTERFACE)
add_dependencies(cfear_version cfear_version_header)
target_include_directories(cfear_version INTERFACE $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/generated>)
