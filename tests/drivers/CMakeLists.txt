# Driver tests: CAN sinks, GPIO outputs, Navtech TCP client.
find_package(Threads REQUIRED)
cfear_add_test(drivers_can_sinks_test SOURCES can_sinks_test.cpp LIBS cfear_can_drivers LABELS unit)
cfear_add_test(drivers_gpio_test SOURCES gpio_test.cpp LIBS cfear_gpio LABELS unit)
if(TARGET cfear_navtech_client)
  cfear_add_test(drivers_navtech_tcp_client_test SOURCES navtech_tcp_client_test.cpp navtech_tcp_wake_test.cpp
                 LIBS cfear_navtech_client Threads::Threads LABELS unit)
endif()
