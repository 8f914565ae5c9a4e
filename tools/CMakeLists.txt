# tools/: the `cfear` command-line tool and the libraries only it uses.
foreach(part sim eval serve cfear)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
