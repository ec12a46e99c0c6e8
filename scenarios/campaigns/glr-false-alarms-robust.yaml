name: glr-false-alarms-robust
description: >-
  glr-false-alarms with the robust GLR configuration of docs/fdi.md (the diagnoser's stated model
  uncertainty: lateral ±30 %, longitudinal ±35 %, control ±15 %, and bias states on U̇, Ẇ, Q̇;
  a statement of the user's, never read from the plant), the same samples otherwise. Fault-free
  flights for the GLR test's false-alarm rate at every stated rate (docs/fdi.md "ROC and delay
  curves"): the ROC base (no manoeuvre, the test set for 0.001 per hour) flown 60 s with
  no fault in light, moderate and severe air, 8 turbulence/noise seeds per air (other seeds than
  glr-roc's). Each run's roc section holds its first alarm at every rate from 0.001 per hour.
scenario: base/glr-quiet.yaml
set:
  faults: []
  duration_s: 60.0
  diagnosis.model_uncertainty: {lateral: 0.3, longitudinal: 0.35, control: 0.15}
  diagnosis.bias_sigma: {U_fps2: 0.5, W_fps2: 5.0, Q_radps2: 0.2}
  diagnosis.bias_tau_s: 600.0
sampling: {method: mc, n: 8, seed: 25}
vary:
  - {path: mismatch.turbulence.severity, label: turbulence, dist: grid, values: [light, moderate, severe]}
  - {path: mismatch.seed, label: seed, dist: integers, low: 0, high: 2147483647}
report:
  metric: roc.rates.at_1000_per_h.exceedances
  worst: 3
  maps:
    - [turbulence, seed]
