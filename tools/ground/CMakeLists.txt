# flydar-ground: the ground-station subscriber (live terminal view, map/trajectory snapshots,
# Foxglove WebSocket server).
#   core/  flydar_ground_core: view model, link statistics, terminal rendering, snapshots,
#          Foxglove protocol and messages, the WebSocket server (POSIX sockets). No DDS.
#   node/  flydar-ground: DDS readers -> core, plus the message conversions.
if(NOT TARGET flydar_map)
  # common/map comes with the simulator's branch; until it is merged there is nothing to build here.
  message(STATUS "tools/ground: skipped, it needs flydar_map (common/map)")
  return()
endif()
find_package(OpenSSL REQUIRED)          # SHA-1 of the WebSocket handshake (libssl-dev)
find_package(nlohmann_json 3 REQUIRED)  # nlohmann-json3-dev

flydar_add_library(flydar_ground_core
  SOURCES
    core/src/base64.cpp core/src/config.cpp core/src/link_stats.cpp core/src/view_model.cpp
    core/src/terminal_view.cpp core/src/snapshot.cpp core/src/keyboard.cpp
    core/src/ws/handshake.cpp core/src/ws/frame.cpp core/src/ws/server.cpp core/src/ws/client.cpp
    core/src/foxglove/protocol.cpp core/src/foxglove/schemas.cpp core/src/foxglove/encode.cpp
    core/src/foxglove/server.cpp
  INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/core/include
  PUBLIC_DEPS flydar_common flydar_map flydar_plot
  PRIVATE_DEPS OpenSSL::Crypto nlohmann_json::nlohmann_json)

flydar_add_gtest(ground_core
  SOURCES
    core/src/base64_test.cpp core/src/config_test.cpp core/src/link_stats_test.cpp
    core/src/view_model_test.cpp core/src/terminal_view_test.cpp core/src/snapshot_test.cpp
    core/src/ws/handshake_test.cpp core/src/ws/frame_test.cpp core/src/ws/server_test.cpp
    core/src/foxglove/protocol_test.cpp core/src/foxglove/messages_test.cpp
    core/src/foxglove/server_test.cpp
  DEPS flydar_ground_core nlohmann_json::nlohmann_json)

flydar_add_library(flydar_ground_convert
  SOURCES node/convert.cpp
  INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/node
  PUBLIC_DEPS flydar_ground_core flydar_msgs flydar_dds)

flydar_add_gtest(ground_convert SOURCES node/convert_test.cpp DEPS flydar_ground_convert)

flydar_add_executable(ground SOURCES node/main.cpp node/ground_node.cpp DEPS flydar_ground_convert flydar_dds)

flydar_add_bench(ground SOURCES bench/ground_bench.cpp DEPS flydar_ground_core)
