name: glr-false-alarms-severe-design
description: >-
  The plain GLR test designed for the air it flies (docs/fdi.md "False alarms over hours"): the
  ROC base with the filter's design_turbulence severe (its Dryden forming filters at the MIL-F-8785C
  severe intensities), flown 600 s with no fault in severe air, 4 turbulence/noise seeds: 0.67 flight
  hour, less the warm-up. The test is set for 0.001 per hour; each run's roc section holds its
  first alarm at every stated rate from there.
scenario: base/glr-quiet.yaml
set:
  faults: []
  duration_s: 600.0
  mismatch.turbulence.severity: severe
  diagnosis.design_turbulence: {severity: severe}
sampling: {method: mc, n: 4, seed: 35}
vary:
  - {path: mismatch.seed, label: seed, dist: integers, low: 0, high: 2147483647}
report:
  metric: roc.rates.at_1000_per_h.first_alarm_s
  worst: 3
