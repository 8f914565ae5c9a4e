# Run at every build (cmake -P, from cmake/version.cmake's cfear_version_header target): writes
# the version header with the source tree's current revision, touching the file only when the
# text changes, so a commit is reflected in the next build and an unchanged tree rebuilds nothing.
# In: SOURCE_DIR, TEMPLATE, OUTPUT, PROJECT_VERSION, CMAKE_BUILD_TYPE, GIT_EXECUTABLE (may be empty).
set(CFEAR_GIT_REVISION "unknown")
if(GIT_EXECUTABLE)
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --dirty --abbrev=12
                  WORKING_DIRECTORY ${SOURCE_DIR}
                  OUTPUT_VARIABLE _cfear_rev OUTPUT_STRIP_TRAILING_WHITESPACE
                  RESULT_VARIABLE _cfear_rev_rc ERROR_QUIET)
  if(_cfear_rev_rc EQUAL 0 AND NOT _cfear_rev STREQUAL "")
    set(CFEAR_GIT_REVISION "${_cfear_rev}")
  endif()
endif()
configure_file(${TEMPLATE} ${OUTPUT}.tmp @ONLY)
file(COPY_FILE ${OUTPUT}.tmp ${OUTPUT} ONLY_IF_DIFFERENT)
file(REMOVE ${OUTPUT}.tmp)
