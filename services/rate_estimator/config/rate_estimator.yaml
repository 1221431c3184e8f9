# flydar-rate-estimator configuration (every key optional; the defaults are shown).
# Units are in the key names. See services/rate_estimator/README.md for what each does.
method: own                # own | paper
tick_hz: 200               # output rate; also the paper EKF's period Ts = 1 / tick_hz
gyro_range_rad_s: 34.906585  # +-2000 deg/s, when IMU samples do not say

paper:                     # the ICRA 2020 EKF (paper_ekf.hpp); tuned on the rig scenario
  q_bias: 3.0e-5           # process noise of w_bias per tick, (rad/s)^2
  q_y: 1.0e-9              # process noise of the sinusoid states per tick
  r: 1.0e-4                # variance of the normalised magnetometer x
  centre_magnetometer: true  # remove the running mean of m_x, m_y (the paper assumes a calibrated magnetometer)

own:                       # the project's estimator (quadrature_tracker.hpp)
  rate_time_constant_s: 0.5  # first-order response of the spin rate to throttle
  target_walk: 0.3         # rad/s/sqrt(s): how fast the commanded rate wanders in steady state
  use_centripetal: true    # use the accelerometer's centripetal acceleration (IMU off the spin axis)
  gyro_noise_rad_s: 0.005
  gyro_sample_hz: 0        # point samples averaged into each IMU gyro value; 0 = a continuous mean
                           # (PX4's integrator); the simulator (tools/sim) averages 1000 Hz samples
  mag_latency_sd_s: 0.0005 # unknown magnetometer delivery latency, 1 sigma
  timing:
    jitter_s: 0.00015      # magnetometer sample instants stray this far from their grid
