# flydar-eval-run: summary and pictures of a recorded run (the main job's last step).
flydar_add_library(flydar_run_eval SOURCES src/run_eval.cpp
  PUBLIC_DEPS flydar_common PRIVATE_DEPS flydar_mcap flydar_record_core flydar_slam_eval flydar_plot flydar_msgs)
flydar_add_executable(eval-run SOURCES src/main.cpp DEPS flydar_run_eval)
flydar_add_gtest(run-eval SOURCES src/run_eval_test.cpp
  DEPS flydar_run_eval flydar_mcap flydar_record_core flydar_msgs)
