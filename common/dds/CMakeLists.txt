# flydar_dds: the only place that talks to Fast DDS directly. Nodes link it; cores never do.
flydar_add_library(flydar_dds
  SOURCES src/participant.cpp src/qos.cpp src/topics.cpp src/node.cpp
  PUBLIC_DEPS flydar_msgs flydar_common fastrtps fastcdr)

flydar_add_gtest(dds
  SOURCES test/dds_test.cpp
  DEPS flydar_dds
  LABELS integration
  TIMEOUT 120)
