# The paper's rotating-rig experiment (Fig. 6): no translation, 15 rate steps from 3 to 11 Hz,
# twice the gyro's 5.56 Hz limit.   flydar-sim --config tools/sim/scenarios/rig.yaml --fast ...
scenario: rig
world: lab
rig:
  first_hz: 3.0
  last_hz: 11.0
  steps: 15
  step_s: 8.0
