# flydar-eval-scan: the laser path on the simulator against truth (metrics, PNG pictures).
# Needs the simulator core and the rate estimator core; without them only the metrics library builds.
flydar_add_library(flydar_eval_scan SOURCES src/metrics.cpp PUBLIC_DEPS flydar_scan_assembler_core)
flydar_add_gtest(eval_scan SOURCES src/metrics_test.cpp DEPS flydar_eval_scan)

if(EXISTS ${PROJECT_SOURCE_DIR}/tools/sim/core/CMakeLists.txt AND
   EXISTS ${PROJECT_SOURCE_DIR}/services/rate_estimator/core/CMakeLists.txt)
  flydar_add_library(flydar_eval_sim_rate SOURCES src/sim_rate.cpp
    PUBLIC_DEPS flydar_sim_core flydar_rate_estimator_core)
  flydar_add_executable(eval-scan SOURCES src/main.cpp src/pipeline.cpp
    DEPS flydar_eval_scan flydar_eval_sim_rate flydar_sim_core flydar_rate_estimator_core flydar_laser_gateway_core flydar_plot)
else()
  message(STATUS "flydar-eval-scan needs tools/sim and services/rate_estimator: not built")
endif()
