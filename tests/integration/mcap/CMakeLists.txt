# MCAP integration tests: an independent reader (npm packages, installed into the build tree by
# the test's set-up) on files flydar_mcap wrote; record -> play -> record over DDS; SIGKILL while
# recording.
set(reader_dir ${CMAKE_CURRENT_BINARY_DIR}/reader)
foreach(f package.json package-lock.json read_mcap.cjs)
  configure_file(reader/${f} ${reader_dir}/${f} COPYONLY)
endforeach()

flydar_add_gtest(mcap-independent-reader
  SOURCES independent_reader_test.cpp
  DEPS flydar_record_core
  LABELS integration TIMEOUT 300)
if(TARGET test-mcap-independent-reader)
  target_compile_definitions(test-mcap-independent-reader PRIVATE FLYDAR_MCAP_READER_DIR="${reader_dir}")
endif()

flydar_add_gtest(mcap-record-play
  SOURCES record_play_test.cpp
  DEPS flydar_record_core flydar_test_support
  LABELS integration TIMEOUT 300)
if(TARGET test-mcap-record-play)
  flydar_test_depends(test-mcap-record-play flydar-record flydar-play flydar-contract)
endif()
