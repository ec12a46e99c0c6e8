name: glr-false-alarms-long
description: >-
  The plain GLR test's false-alarm rate over long fault-free flight within its design statement
  (docs/fdi.md "False alarms over hours"): the ROC base (nominal exact plant, no manoeuvre, the
  test set for 0.001 per hour) flown 600 s with no fault in light and moderate air (the filter is
  designed for moderate air), 12 turbulence/noise seeds per air: 4 flight hours, less the warm-up.
  Each run's roc section holds its first alarm at every stated rate from 0.001 per hour.
scenario: base/glr-quiet.yaml
set:
  faults: []
  duration_s: 600.0
sampling: {method: mc, n: 12, seed: 31}
vary:
  - {path: mismatch.turbulence.severity, label: turbulence, dist: grid, values: [light, moderate]}
  - {path: mismatch.seed, label: seed, dist: integers, low: 0, high: 2147483647}
report:
  metric: roc.rates.at_1000_per_h.first_alarm_s
  worst: 3
  maps:
    - [turbulence, seed]
