# Global sanitizer flags, chosen by a preset through CFEAR_SANITIZE.
if(CFEAR_SANITIZE)
  string(REPLACE ";" "," _cfear_san "${CFEAR_SANITIZE}")
  add_compile_options(-fsanitize=${_cfear_san} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${_cfear_san})
  message(STATUS "cfear: sanitizers ${_cfear_san}")
endif()
