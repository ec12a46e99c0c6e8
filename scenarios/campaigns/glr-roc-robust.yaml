name: glr-roc-robust
description: >-
  glr-roc with the robust GLR configuration of docs/fdi.md (the diagnoser's stated model
  uncertainty: lateral ±30 %, longitudinal ±35 %, control ±15 %, and bias states on U̇, Ẇ, Q̇ —
  the user's statement of how wrong the diagnoser's model may be, never read from the plant's
  mismatch) on the nominal plant; otherwise the same samples, arms and faults: a loss of each
  surface (eta 0.5 or 0; eta 1 the fault-free arm) at 10 s with no manoeuvre, in light, moderate
  and severe air, 4 seeds per cell.
scenario: base/glr-quiet.yaml
set:
  diagnosis.model_uncertainty: {lateral: 0.3, longitudinal: 0.35, control: 0.15}
  diagnosis.bias_sigma: {U_fps2: 0.5, W_fps2: 5.0, Q_radps2: 0.2}
  diagnosis.bias_tau_s: 600.0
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
