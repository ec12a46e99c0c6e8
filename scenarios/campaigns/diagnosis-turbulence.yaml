name: diagnosis-turbulence
description: >-
  Detection delay and false alarms of the estimator (designed for moderate turbulence) against the
  plant's MIL-F-8785C severity: the rudder lost at 10 s (rudder_eta 0) or no fault (rudder_eta 1:
  every declaration is a false alarm), 30 s each, NPA from the estimator's declarations. The
  seeds (turbulence and sensor noise) are drawn from the campaign seed, the same in every cell
  and in diagnosis-turbulence-assumed.yaml (common random numbers).
scenario: base/diagnosis-turbulence.yaml
compare: [npa]
sampling: {method: mc, n: 3, seed: 14}
vary:
  - {path: mismatch.turbulence.severity, label: turbulence, dist: grid, values: [light, moderate, severe]}
  - {path: "faults[0].eta", label: rudder_eta, dist: grid, values: [0.0, 1.0]}
  - {path: mismatch.seed, label: seed, dist: integers, low: 0, high: 2147483647}
report:
  metric: diagnosis.false_alarms
  worst: 4
  maps:
    - [turbulence, rudder_eta]
  map_metric: diagnosis.false_alarms
  cdf: [diagnosis.first.delay_s, diagnosis.false_alarms, handling.load_factor.max.value]
