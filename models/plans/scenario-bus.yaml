# The worst single bus failure of dp-8az.yaml: bus A blacks out after the 20-min warm-up
# (its two thrusters, a quarter of the thrust, lost for the rest of the run); the start
# is the intact scenario's.
kind: scenario
name: bus A blackout at 20 min
ramp: 5min
set_point: [0, 0]
heading_deg: 0
mode: station_keeping
commands:
  - {at: 20min, command: fail, target: A, failure: blackout}
