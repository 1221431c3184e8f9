# The message contract. fastddsgen generates the C++ types and their CDR serialisation at build
# time; a CMake script also embeds one self-contained IDL text per type (MCAP schemas).
set(FLYDAR_IDL_NAMES Common Imu ImuBatch Rate Laser Scan Slam Health Truth CACHE INTERNAL "IDL files of the contract")
set(FLYDAR_IDL_DIR ${CMAKE_CURRENT_SOURCE_DIR} CACHE INTERNAL "IDL source folder")
set(gen ${CMAKE_CURRENT_BINARY_DIR}/gen/flydar/msg)

find_program(FASTDDSGEN fastddsgen REQUIRED)

set(idl_files "")
set(gen_sources "")
set(gen_headers "")
foreach(n IN LISTS FLYDAR_IDL_NAMES)
  list(APPEND idl_files ${CMAKE_CURRENT_SOURCE_DIR}/${n}.idl)
  list(APPEND gen_sources ${gen}/${n}.cxx ${gen}/${n}PubSubTypes.cxx)
  list(APPEND gen_headers ${gen}/${n}.h ${gen}/${n}PubSubTypes.h)
endforeach()

add_custom_command(
  OUTPUT ${gen_sources} ${gen_headers}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${gen}
  COMMAND ${FASTDDSGEN} -replace -cs -d ${gen} -I ${CMAKE_CURRENT_SOURCE_DIR} ${idl_files}
  DEPENDS ${idl_files}
  COMMENT "fastddsgen: generating the flydar::msg types"
  VERBATIM)

# Generated code: compiled without the project's warning set (not ours to fix), headers SYSTEM.
add_library(flydar_msgs STATIC ${gen_sources})
target_include_directories(flydar_msgs SYSTEM PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/gen
                                                     ${CMAKE_CURRENT_BINARY_DIR}/gen/flydar/msg)
target_link_libraries(flydar_msgs PUBLIC fastcdr fastrtps)
target_compile_options(flydar_msgs PRIVATE -w)
flydar_target_sanitize(flydar_msgs)

# Embedded schemas: flydar::idl::text("flydar::msg::ImuSample") -> one IDL text with its includes
# inlined (no preprocessor lines), as MCAP's omgidl schema encoding wants.
set(embed_out ${CMAKE_CURRENT_BINARY_DIR}/embedded/idl_texts.cpp)
add_custom_command(
  OUTPUT ${embed_out}
  COMMAND ${CMAKE_COMMAND} -DIDL_DIR=${CMAKE_CURRENT_SOURCE_DIR} "-DIDL_NAMES=${FLYDAR_IDL_NAMES}"
          -DOUT=${embed_out} -P ${PROJECT_SOURCE_DIR}/cmake/EmbedIdl.cmake
  DEPENDS ${idl_files} ${PROJECT_SOURCE_DIR}/cmake/EmbedIdl.cmake
  COMMENT "Embedding flattened IDL texts"
  VERBATIM)
flydar_add_library(flydar_idl_texts SOURCES ${embed_out}
                   INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/include)
