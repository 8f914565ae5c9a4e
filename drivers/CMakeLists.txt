# drivers/: everything that talks to the outside world. One sub-folder per driver family.
foreach(part datasets navtech can gpio assembly capture)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
