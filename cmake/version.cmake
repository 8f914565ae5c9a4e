# cfear_version: the release (project VERSION) and the source revision, baked into a generated
# header at configure time so `cfeard --version`, `cfear --version` and cfeard's start-up log say
# what is running. The revision is `git describe --always --dirty` of the source tree, "unknown"
# outside a git checkout (a source tarball). It is read when cmake configures, not at every build:
# re-run cmake (any preset does) after committing to refresh it.
find_package(Git QUIET)
set(CFEAR_GIT_REVISION "unknown")
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --dirty --abbrev=12
                  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                  OUTPUT_VARIABLE _cfear_rev OUTPUT_STRIP_TRAILING_WHITESPACE
                  RESULT_VARIABLE _cfear_rev_rc ERROR_QUIET)
  if(_cfear_rev_rc EQUAL 0 AND NOT _cfear_rev STREQUAL "")
    set(CFEAR_GIT_REVISION "${_cfear_rev}")
  endif()
endif()
configure_file(${CMAKE_CURRENT_LIST_DIR}/templates/version.hpp.in
               ${CMAKE_BINARY_DIR}/generated/cfear/version.hpp @ONLY)
add_library(cfear_version INTERFACE)
target_include_directories(cfear_version INTERFACE $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/generated>)
