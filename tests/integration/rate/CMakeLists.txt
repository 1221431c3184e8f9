# End-to-end: MAVLink over UDP -> flydar-imu-gateway -> flydar-rate-estimator -> a subscriber.
flydar_add_gtest(rate_chain
  SOURCES rate_chain_test.cpp
  DEPS flydar_test_support flydar_dds flydar_msgs flydar_rate_synthetic flydar_eval_rate flydar_common
  LABELS integration
  TIMEOUT 180)
add_dependencies(test-rate_chain flydar-imu-gateway flydar-rate-estimator)
if(TARGET flydar-sim)
  add_dependencies(test-rate_chain flydar-sim)
endif()
