# Benchmarks of the rate estimator (not run by CTest). With the simulator in the tree
# (tools/sim), the scenarios come from it; otherwise from synthetic look-alikes.
set(have_sim 0)
if(EXISTS ${PROJECT_SOURCE_DIR}/tools/sim/core/CMakeLists.txt)
  set(have_sim 1)
endif()
flydar_add_library(flydar_rate_bench_scenarios SOURCES scenarios.cpp INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}
  PUBLIC_DEPS flydar_eval_rate flydar_rate_synthetic flydar_rate_estimator_io)
target_compile_definitions(flydar_rate_bench_scenarios PUBLIC FLYDAR_HAVE_SIM=${have_sim})
if(have_sim)
  target_link_libraries(flydar_rate_bench_scenarios PUBLIC flydar_sim_core)
endif()
flydar_add_bench(rate-accuracy SOURCES accuracy.cpp DEPS flydar_rate_bench_scenarios CLI11::CLI11)
flydar_add_bench(rate-throughput SOURCES throughput.cpp DEPS flydar_rate_bench_scenarios CLI11::CLI11)
flydar_add_bench(rate-latency SOURCES latency.cpp
  DEPS flydar_rate_synthetic flydar_dds flydar_msgs flydar_test_support CLI11::CLI11)
add_dependencies(bench-rate-latency flydar-imu-gateway flydar-rate-estimator)
