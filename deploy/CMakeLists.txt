# Deployment material: Fast DDS XML profiles (dds/), service sets (sets/), systemd units (systemd/),
# security material generator (security/). Nothing here is built; the test loads all of it.
flydar_add_gtest(deploy
  SOURCES test/deploy_test.cpp
  DEPS flydar_launch flydar_dds flydar_test_support
  LABELS integration
  TIMEOUT 300)
