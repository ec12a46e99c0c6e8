name: glr-roc-kinds
description: >-
  The GLR test's ROC and delay for the other kinds on the rudder (stuck 0.01 rad from trim,
  floating) beside its loss, at 10 s with no manoeuvre, in light, moderate and severe air, 4 seeds.
  The law arms here set the fault, not the law: every arm flies the same law, diagnoser and samples.
scenario: base/glr-quiet.yaml
sampling: {method: mc, n: 4, seed: 23}
vary:
  - {path: mismatch.turbulence.severity, label: turbulence, dist: grid, values: [light, moderate, severe]}
  - {path: mismatch.seed, label: seed, dist: integers, low: 0, high: 2147483647}
laws:
  - {label: stuck, set: {"faults[0]": {surface: rudder, kind: stuck, position_rad: 0.01, time_s: 10.0}}}
  - {label: floating, set: {"faults[0]": {surface: rudder, kind: floating, time_s: 10.0}}}
report:
  metric: roc.rates.at_1_per_h.delay_s
  worst: 3
  maps:
    - [turbulence, seed]
