flydar_add_gtest(contract_two_process
  SOURCES contract_test.cpp
  DEPS flydar_test_support
  LABELS integration
  TIMEOUT 120)
flydar_test_depends(test-contract_two_process flydar-contract)
