name: glr-roc-severe-design
description: >-
  What designing the plain GLR test for severe air costs in detection (docs/fdi.md "False alarms
  over hours"): glr-roc's severe-air cells (a loss of each surface, eta 0.5 or 0, eta 1 the
  fault-free arm, at 10 s with no manoeuvre, the same 4 seeds) with the filter's design_turbulence
  severe instead of moderate.
scenario: base/glr-quiet.yaml
set:
  mismatch.turbulence.severity: severe
  diagnosis.design_turbulence: {severity: severe}
sampling: {method: mc, n: 4, seed: 21}
vary:
  - {path: "faults[0].surface", label: surface, dist: grid, values: [elevator, aileron, rudder]}
  - {path: "faults[0].eta", label: eta, dist: grid, values: [1.0, 0.5, 0.0]}
  - {path: mismatch.seed, label: seed, dist: integers, low: 0, high: 2147483647}
report:
  metric: roc.rates.at_1_per_h.delay_s
  worst: 3
  maps:
    - [surface, eta]
