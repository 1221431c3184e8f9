# Benchmarks of the rate estimator (not run by CTest).
flydar_add_bench(rate_experiment SOURCES experiment.cpp
  DEPS flydar_rate_estimator_core flydar_rate_synthetic flydar_eval_rate)
