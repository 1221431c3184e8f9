# Project-wide CMake helpers: warnings, libraries, executables, tests.
include_guard(GLOBAL)

# Warnings for every project target (generated code is exempt: it is not ours to fix).
function(flydar_target_warnings target)
  target_compile_options(${target} PRIVATE
    -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast -Wcast-align
    -Woverloaded-virtual -Wconversion -Wno-sign-conversion -Wdouble-promotion
    -Wformat=2 -Wimplicit-fallthrough)
  if(FLYDAR_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(FLYDAR_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # GCC 12 under -fsanitize=address at -O1 reports std::vector fills as overflowing
    # (-Wstringop-overflow) and std::regex's internal std::function as maybe uninitialised: known
    # false positives of the instrumented code (clang, the fuzz build, has neither). The plain
    # build (tools/test.sh main stage) keeps both.
    target_compile_options(${target} PRIVATE -Wno-stringop-overflow -Wno-maybe-uninitialized)
  endif()
  if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    # Clang's -Wdouble-promotion also flags plain float -> double initialisations, assignments,
    # returns and arguments (GCC's flags only a float operand promoted to match a double one),
    # which this tree does on purpose where float storage meets double computation (scan ranges,
    # grid probabilities). GCC's reading is the project's rule; clang builds leave it to GCC.
    target_compile_options(${target} PRIVATE -Wno-double-promotion)
  endif()
endfunction()

function(flydar_target_sanitize target)
  if(FLYDAR_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=${FLYDAR_SANITIZE} -fno-omit-frame-pointer)
    target_link_options(${target} PRIVATE -fsanitize=${FLYDAR_SANITIZE})
  endif()
endfunction()

# In a sanitized build, executables (tests, benchmarks, the services' thin nodes, tools) compile
# at -O0 when FLYDAR_SANITIZE_EXE_O0 is on: they are two thirds of the compile time, GCC compiles
# them ~2.7x faster at -O0 than at -O1 under -fsanitize=address,undefined, and the instrumentation
# is the same (reports are, if anything, more precise). The libraries, where the algorithms and
# the tests' run time live, keep the build type's level.
function(flydar_target_executable_opt target)
  if(FLYDAR_SANITIZE AND FLYDAR_SANITIZE_EXE_O0)
    target_compile_options(${target} PRIVATE -O0)
  endif()
endfunction()

# flydar_add_library(name SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...] [INCLUDE dir])
# A static library with the project's warnings; its include/ folder (or INCLUDE) is public.
function(flydar_add_library name)
  cmake_parse_arguments(A "" "INCLUDE" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(${name} STATIC ${A_SOURCES})
  if(NOT A_INCLUDE)
    set(A_INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/include)
  endif()
  target_include_directories(${name} PUBLIC ${A_INCLUDE})
  target_link_libraries(${name} PUBLIC ${A_PUBLIC_DEPS} PRIVATE ${A_PRIVATE_DEPS})
  flydar_target_warnings(${name})
  flydar_target_sanitize(${name})
endfunction()

# flydar_add_executable(name SOURCES ... [DEPS ...])  ->  build/bin/flydar-<name>
function(flydar_add_executable name)
  cmake_parse_arguments(A "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(flydar-${name} ${A_SOURCES})
  target_link_libraries(flydar-${name} PRIVATE ${A_DEPS})
  flydar_target_warnings(flydar-${name})
  flydar_target_sanitize(flydar-${name})
  flydar_target_executable_opt(flydar-${name})
endfunction()

# flydar_add_gtest(name SOURCES ... [DEPS ...] [LABELS ...] [TIMEOUT s] [SERIAL])
# A GoogleTest binary (build/bin/test-<name>) registered test by test with CTest.
function(flydar_add_gtest name)
  if(NOT FLYDAR_BUILD_TESTS)
    return()
  endif()
  cmake_parse_arguments(A "SERIAL" "TIMEOUT" "SOURCES;DEPS;LABELS" ${ARGN})
  if(NOT A_TIMEOUT)
    set(A_TIMEOUT 120)
  endif()
  if(FLYDAR_SANITIZE)
    # Sanitized code runs 2-4x slower (the whole suite runs so in CI): the limits scale with it.
    math(EXPR A_TIMEOUT "${A_TIMEOUT} * 3")
  endif()
  if(NOT A_LABELS)
    set(A_LABELS unit)
  endif()
  add_executable(test-${name} ${A_SOURCES})
  target_link_libraries(test-${name} PRIVATE ${A_DEPS} GTest::gtest GTest::gmock GTest::gtest_main)
  target_compile_definitions(test-${name} PRIVATE
    FLYDAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}" FLYDAR_BINARY_DIR="${PROJECT_BINARY_DIR}")
  flydar_target_warnings(test-${name})
  flydar_target_sanitize(test-${name})
  flydar_target_executable_opt(test-${name})
  set(props LABELS "${A_LABELS}" TIMEOUT ${A_TIMEOUT})
  if(A_SERIAL)
    list(APPEND props RUN_SERIAL TRUE)
  endif()
  gtest_discover_tests(test-${name} DISCOVERY_MODE PRE_TEST
    PROPERTIES ${props}
    WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
endfunction()

# flydar_add_bench(name SOURCES ... [DEPS ...])  ->  build/bin/bench-<name> (not run by CTest)
function(flydar_add_bench name)
  if(NOT FLYDAR_BUILD_BENCH)
    return()
  endif()
  cmake_parse_arguments(A "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(bench-${name} ${A_SOURCES})
  target_link_libraries(bench-${name} PRIVATE ${A_DEPS})
  target_compile_definitions(bench-${name} PRIVATE
    FLYDAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}" FLYDAR_BINARY_DIR="${PROJECT_BINARY_DIR}")
  flydar_target_warnings(bench-${name})
  flydar_target_sanitize(bench-${name})
  flydar_target_executable_opt(bench-${name})
endfunction()

# Adds every immediate subfolder of `parent` that has a CMakeLists.txt, in name order.
function(flydar_add_subdirectories parent)
  file(GLOB children LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/${parent}
       ${CMAKE_CURRENT_SOURCE_DIR}/${parent}/*)
  list(SORT children)
  foreach(child IN LISTS children)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${parent}/${child}/CMakeLists.txt)
      add_subdirectory(${parent}/${child})
    endif()
  endforeach()
endfunction()

# flydar_test_depends(test_target dep ...): the test needs these executables built first. A no-op
# when tests are not built (FLYDAR_BUILD_TESTS=OFF), so such configurations still configure.
function(flydar_test_depends test_target)
  if(TARGET ${test_target})
    add_dependencies(${test_target} ${ARGN})
  endif()
endfunction()
