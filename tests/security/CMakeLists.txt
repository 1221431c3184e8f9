# Security checks: nothing secret in the tree; the two-host sets secure by default (the DDS
# Security system tests are in tests/system).
flydar_add_gtest(security-tree SOURCES no_secrets_test.cpp secure_default_test.cpp DEPS flydar_launch_core LABELS unit)
