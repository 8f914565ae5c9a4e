# firmware_if tests: Navtech codec and stream decoder, CAN packer/consumer, DBC contract.
cfear_add_test(firmware_if_navtech_codec_test
  SOURCES navtech_codec_test.cpp
  LIBS cfear::firmware_if)
cfear_add_test(firmware_if_navtech_stream_test
  SOURCES navtech_stream_test.cpp
  LIBS cfear::firmware_if)
cfear_add_test(firmware_if_navtech_alloc_test
  SOURCES navtech_alloc_test.cpp
  LIBS cfear::firmware_if)
cfear_add_test(firmware_if_can_codec_test
  SOURCES can_codec_test.cpp
  LIBS cfear::firmware_if)
cfear_add_test(firmware_if_can_consumer_test
  SOURCES can_consumer_test.cpp
  LIBS cfear::firmware_if)
cfear_add_test(firmware_if_can_dbc_test
  SOURCES can_dbc_test.cpp dbc_parser.cpp
  LIBS cfear::firmware_if)
cfear_add_test(firmware_if_protobuf_test
  SOURCES protobuf_test.cpp
  LIBS cfear::firmware_if)
cfear_add_test(firmware_if_can_long_drive_test
  SOURCES can_long_drive_test.cpp dbc_parser.cpp
  LIBS cfear::firmware_if)
