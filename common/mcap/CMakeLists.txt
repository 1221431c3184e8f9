# flydar_mcap: the project's own MCAP writer and reader (no DDS), written from the MCAP
# specification: chunked and indexed files with CRCs and optional zstd, log-time ordered reading,
# recovery of unfinished files.
flydar_add_library(flydar_mcap
  SOURCES src/codec.cpp src/records.cpp src/compression.cpp src/file.cpp src/writer.cpp src/reader.cpp
          src/recover.cpp
  PRIVATE_DEPS PkgConfig::ZSTD ZLIB::ZLIB)

flydar_add_gtest(mcap
  SOURCES src/records_test.cpp src/writer_reader_test.cpp src/corrupt_test.cpp src/recover_test.cpp
          src/reader_fuzz.cpp
  DEPS flydar_mcap)

flydar_add_bench(mcap SOURCES src/mcap_bench.cpp DEPS flydar_mcap)
# Its libFuzzer target lives with the others: tests/fuzz (fuzz-mcap-reader).
