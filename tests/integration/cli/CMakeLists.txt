# Every flydar-* executable in build/bin follows the command-line conventions.
flydar_add_gtest(cli_conventions SOURCES cli_conventions_test.cpp DEPS flydar_test_support LABELS integration TIMEOUT 300)
