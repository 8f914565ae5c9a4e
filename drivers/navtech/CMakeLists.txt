# cfear_navtech_client: TCP transport to a Navtech radar (Colossus protocol from firmware_if).
if(NOT TARGET cfear::firmware_if)  # firmware_if still being written: nothing to build yet
  return()
endif()
add_library(cfear_navtech_client src/tcp_client.cpp)
add_library(cfear::navtech_client ALIAS cfear_navtech_client)
target_include_directories(cfear_navtech_client PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(cfear_navtech_client PUBLIC cfear::firmware_if)
cfear_warnings(cfear_navtech_client)
