# flydar-ground against a publisher process over DDS, with WebSocket clients (our own and, when
# Node.js is installed, Node's built-in WebSocket as an independent implementation).
if(NOT TARGET flydar-ground)
  return()  # tools/ground was skipped (see its CMakeLists.txt)
endif()
find_package(nlohmann_json 3 REQUIRED)
flydar_add_gtest(ground_two_process
  SOURCES ground_test.cpp
  DEPS flydar_test_support flydar_dds flydar_ground_core nlohmann_json::nlohmann_json
  LABELS integration
  TIMEOUT 120)
target_compile_definitions(test-ground_two_process PRIVATE
  FLYDAR_GROUND_JS_CLIENT="${CMAKE_CURRENT_SOURCE_DIR}/foxglove_client.mjs")
flydar_test_depends(test-ground_two_process flydar-ground)
