# cfear_warnings(<target>): the project's warning set, applied to every first-party target.
# Third-party headers (Eigen, spdlog, toml++, CLI11, Catch2) are included as SYSTEM so their
# warnings never fail our -Werror build.
function(cfear_warnings target)
  target_compile_options(${target} PRIVATE
    -Wall -Wextra -Wpedantic -Wconversion -Wsign-conversion -Wshadow
    -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Woverloaded-virtual
    -Wnull-dereference -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough)
  if(CFEAR_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
