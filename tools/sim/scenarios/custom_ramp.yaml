# A custom flight from files: a slow rate ramp through the gyro limit and back, while drifting
# east across the lab (paths are relative to this file).
scenario: custom
world: lab
flight:
  rate_csv: custom_ramp_rate.csv
  path_csv: custom_ramp_path.csv
  altitude_m: 1.0
