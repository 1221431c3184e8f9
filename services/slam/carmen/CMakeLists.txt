# flydar_carmen: CARMEN log reader (gzip or plain, via zlib).
flydar_add_library(flydar_carmen SOURCES src/reader.cpp PRIVATE_DEPS ZLIB::ZLIB)
flydar_add_gtest(slam-carmen SOURCES src/reader_test.cpp DEPS flydar_carmen ZLIB::ZLIB)
