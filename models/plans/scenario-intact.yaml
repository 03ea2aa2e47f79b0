# The paper plan's intact scenario: station keeping at the origin, heading north, the
# loads ramping up over 5 min; no failure. Its start is the same as the failure
# scenarios' (scenario-bus.yaml, scenario-drift.yaml), so a plan's cases of one design,
# sea state and replicate run the first 20 min once (docs/eval.md, Shared phases).
kind: scenario
name: intact
ramp: 5min
set_point: [0, 0]
heading_deg: 0
mode: station_keeping
