# A drifting reference: DGPS 1 drifts east at 5 cm/s from the end of the 20-min warm-up
# (the voting should reject it before the module follows it far); the start is the
# intact scenario's.
kind: scenario
name: dgps1 drifts at 20 min
ramp: 5min
set_point: [0, 0]
heading_deg: 0
mode: station_keeping
commands:
  - {at: 20min, command: fail, target: dgps1, failure: drift, rate: 0.05, direction_deg: 90}
