# flydar_test_support: helpers for tests that run several processes (ChildProcess, bin_path,
# unique_domain, temp_dir).
flydar_add_library(flydar_test_support SOURCES process.cpp)
target_compile_definitions(flydar_test_support PRIVATE FLYDAR_BINARY_DIR_DEFAULT="${PROJECT_BINARY_DIR}")
