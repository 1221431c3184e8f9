# flydar-record and the libraries it shares with flydar-play:
#  flydar_record_core   (no DDS): omgidl schemas, CDR helpers, the Recording (queue, counters,
#                       chunk flushing, metadata) on top of flydar_mcap.
#  flydar_record_dds    the topic table and type-erased recording readers / playback writers.
flydar_add_library(flydar_record_core
  SOURCES src/schema.cpp src/recording.cpp src/config.cpp
  PUBLIC_DEPS flydar_mcap flydar_idl_texts flydar_msgs flydar_common)
target_include_directories(flydar_record_core PRIVATE src)

flydar_add_library(flydar_record_dds SOURCES src/endpoints.cpp PUBLIC_DEPS flydar_record_core flydar_dds)

flydar_add_executable(record SOURCES src/main.cpp DEPS flydar_record_dds)

flydar_add_gtest(record
  SOURCES src/schema_test.cpp src/recording_test.cpp
  DEPS flydar_record_core)
if(TARGET test-record)
  target_include_directories(test-record PRIVATE src)
endif()
