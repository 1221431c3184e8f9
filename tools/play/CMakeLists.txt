# flydar-play: an MCAP recording back onto the DDS topics. flydar_play_core (no DDS): settings,
# window, timing and acknowledgment pacing; the node shares flydar-record's topic endpoints.
flydar_add_library(flydar_play_core SOURCES src/schedule.cpp src/config.cpp PUBLIC_DEPS flydar_common)
flydar_add_executable(play SOURCES src/main.cpp DEPS flydar_play_core flydar_record_dds)
flydar_add_gtest(play SOURCES src/schedule_test.cpp src/config_test.cpp DEPS flydar_play_core)
