name: glr-false-alarms
description: >-
  Fault-free flights for the GLR test's false-alarm rate at every stated rate (docs/fdi.md "ROC
  and delay curves"): the ROC base (no manoeuvre, the test set for 0.001 per hour) flown 60 s with
  no fault in light, moderate and severe air, 8 turbulence/noise seeds per air (other seeds than
  glr-roc's). Each run's roc section holds its first alarm at every rate from 0.001 per hour.
scenario: base/glr-quiet.yaml
set:
  faults: []
  duration_s: 60.0
sampling: {method: mc, n: 8, seed: 25}
vary:
  - {path: mismatch.turbulence.severity, label: turbulence, dist: grid, values: [light, moderate, severe]}
  - {path: mismatch.seed, label: seed, dist: integers, low: 0, high: 2147483647}
report:
  metric: roc.rates.at_1000_per_h.first_alarm_s
  worst: 3
  maps:
    - [turbulence, seed]
