# flydar-rate-estimator in the simulated set (sim-all.yaml): the shipped defaults
# (services/rate_estimator/config/rate_estimator.yaml) plus what the simulator's IMU model says.
own:
  gyro_sample_hz: 1000     # tools/sim averages 1 kHz point samples into each IMU gyro value
