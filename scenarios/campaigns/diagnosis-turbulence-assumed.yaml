name: diagnosis-turbulence-assumed
description: >-
  The rudder-loss cells of diagnosis-turbulence.yaml flown with the paper's assumed diagnosis
  (t_fdi = 1 s): the same base and air, the first 2 of its 3 seeds (plain Monte-Carlo draws from the
  same campaign seed), so NPA's outcome with the estimator and with a
  perfect diagnosis compare run for run.
scenario: base/diagnosis-turbulence-assumed.yaml
compare: [npa]
sampling: {method: mc, n: 2, seed: 14}
vary:
  - {path: mismatch.turbulence.severity, label: turbulence, dist: grid, values: [light, moderate, severe]}
  - {path: "faults[0].eta", label: rudder_eta, dist: grid, values: [0.0]}
  - {path: mismatch.seed, label: seed, dist: integers, low: 0, high: 2147483647}
report:
  metric: handling.load_factor.max.value
  worst: 3
  maps:
    - [turbulence, rudder_eta]
