name: glr-roc
description: >-
  ROC and delay of the GLR test (docs/fdi.md "ROC and delay curves"): a loss of each surface
  (eta 0.5 or 0; eta 1 is the fault-free arm) at 10 s with no manoeuvre, in light, moderate and
  severe air, 4 turbulence/noise seeds per cell (the same 4 in every cell). Each run's roc section
  holds its first alarm at every stated rate from 0.001 per hour, read from its alarm level.
scenario: base/glr-quiet.yaml
sampling: {method: mc, n: 4, seed: 21}
vary:
  - {path: mismatch.turbulence.severity, label: turbulence, dist: grid, values: [light, moderate, severe]}
  - {path: "faults[0].surface", label: surface, dist: grid, values: [elevator, aileron, rudder]}
  - {path: "faults[0].eta", label: eta, dist: grid, values: [1.0, 0.5, 0.0]}
  - {path: mismatch.seed, label: seed, dist: integers, low: 0, high: 2147483647}
report:
  metric: roc.rates.at_1_per_h.delay_s
  worst: 3
  maps:
    - [turbulence, surface]
