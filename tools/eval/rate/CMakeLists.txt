# flydar-eval-rate: accuracy metrics of rate/heading estimates against truth, Cramér-Rao bounds,
# and the Fig. 6/7-like figures.
flydar_add_library(flydar_eval_rate
  SOURCES src/crb.cpp src/metrics.cpp)
