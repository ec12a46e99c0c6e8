name: glr-roc-kinds-robust
description: >-
  glr-roc-kinds with the robust GLR configuration of docs/fdi.md (the diagnoser's stated model
  uncertainty: lateral ±30 %, longitudinal ±35 %, control ±15 %, and bias states on U̇, Ẇ, Q̇ —
  the user's statement of how wrong the diagnoser's model may be, never read from the plant's
  mismatch) on the nominal plant; otherwise the same samples, arms and faults: the rudder stuck
  0.01 rad from trim and floating at 10 s with no manoeuvre, in light, moderate and severe air,
  4 seeds.
scenario: base/glr-quiet.yaml
set:
  diagnosis.model_uncertainty: {lateral: 0.3, longitudinal: 0.35, control: 0.15}
  diagnosis.bias_sigma: {U_fps2: 0.5, W_fps2: 5.0, Q_radps2: 0.2}
  diagnosis.bias_tau_s: 600.0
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
