# Spin-up, take-off, 45 s hover near 5.8 Hz with pilot-like throttle noise, descent, landing.
scenario: hover
world: lab
flight:
  hover_rate_hz: 5.8
  rate_noise_rms_hz: 0.08
  hover_s: 45.0
  altitude_m: 1.0
