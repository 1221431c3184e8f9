# flydar-eval-rate: accuracy metrics of rate/heading estimates against truth, Cramér-Rao bounds,
# and the Fig. 6/7-like figures.
flydar_add_library(flydar_eval_rate
  SOURCES src/crb.cpp src/metrics.cpp src/truth_csv.cpp src/figure.cpp src/report.cpp
  PUBLIC_DEPS flydar_rate_estimator_io flydar_plot flydar_common)
flydar_add_executable(eval-rate SOURCES src/main.cpp DEPS flydar_eval_rate)
flydar_add_gtest(eval_rate SOURCES src/metrics_test.cpp src/crb_test.cpp DEPS flydar_eval_rate)
