# cfear_warnings(<target>): the project's warning set, applied to every first-party target.
# Third-party headers (Eigen, spdlog, toml++, CLI11, Catch2) are included as SYSTEM so their
# warnings never fail our -Werror build. -Wnull-dereference is left out: GCC 12 at -O2 reports
# false positives inside libstdc++'s std::string when reached through CLI11.
function(cfear_warnings target)
  target_compile_options(${target} PRIVATE
    -Wall -Wextra -Wpedantic -Wconversion -Wsign-conversion -Wshadow
    -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Woverloaded-virtual
    -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough)
  if(CFEAR_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
