# flydar-eval-slam: relation metric (Kümmerle et al. 2009), ATE, map and trajectory pictures.
flydar_add_library(flydar_slam_eval SOURCES src/metrics.cpp src/map_picture.cpp
  PUBLIC_DEPS flydar_slam_core flydar_map flydar_plot)
flydar_add_executable(eval-slam SOURCES src/main.cpp DEPS flydar_slam_eval flydar_common)
flydar_add_gtest(slam-eval SOURCES src/metrics_test.cpp src/map_picture_test.cpp DEPS flydar_slam_eval)
