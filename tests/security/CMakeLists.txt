# Security checks of the tree itself (the DDS Security system tests are in tests/system).
flydar_add_gtest(security-tree SOURCES no_secrets_test.cpp LABELS unit)
