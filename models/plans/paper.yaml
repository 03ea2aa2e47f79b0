# The paper's kind of plan (issue 11: the MOB paper's §5 evaluation): two DP designs
# x three sea states x {intact, worst bus failure, drifting reference} x 5 replications,
# 3 h each. The three scenarios start alike and fail after the same 20-min warm-up, and
# the seed leaves the scenario out (docs/eval.md, Seeds): the cases of one design, sea
# state and replicate form one group that simulates the warm-up once and branches at
# 20 min (30 groups of 3; 90 cases). `mobshift plan run paper.yaml --db paper.db -j 2`.
kind: plan
name: paper
seed: 1998
duration: 3h
dt: 0.5
replications: 5
record_every: 10s
criteria:
  warmup: 20min            # excluded from every statistic; the failures come at its end
  position_limit: 5        # [m]
  heading_limit_deg: 2     # [deg]
  limits:
    radial_error_max: {max: 10}      # [m]
designs:
  - name: builtin
    file: ../mob/module.yaml         # dp-8az.yaml, the built-in PID
  - name: soft
    file: ../mob/module.yaml
    overrides:                       # a slower station-keeping loop
      controller.natural_period[0]: 180
      controller.natural_period[1]: 180
      controller.natural_period[2]: 150
scenarios:
  - name: intact
    file: scenario-intact.yaml
  - name: bus_failure
    file: scenario-bus.yaml
  - name: drifting_dgps
    file: scenario-drift.yaml
environments:
  - name: ss3
    file: ../mob/env-ss3.yaml
  - name: ss5
    file: ../mob/env-ss5.yaml
  - name: ss6
    file: ../mob/env-ss6.yaml
