name: glr-false-alarms-mismatch-robust-more
description: >-
  glr-false-alarms-mismatch-robust on the rest of the shipped mismatch kinds (docs/fdi.md "Plain
  and robust"): the longitudinal derivatives ±30 % (the sets ship ±20 %; the robust statement is
  ±35 %) and the two flight-condition sets, 35,000 ft (scenarios/mismatch/altitude-35000.yaml)
  and ISA + 15 K (isa-plus15.yaml), with the nominal plant. Fault-free 60 s flights in moderate
  air, no manoeuvre, 4 seeds, the robust GLR configuration (the diagnoser's stated model
  uncertainty: lateral ±30 %, longitudinal ±35 %, control ±15 %, and bias states on U̇, Ẇ, Q̇ —
  the user's statement, never read from the plant's mismatch).
scenario: base/glr-quiet.yaml
set:
  faults: []
  duration_s: 60.0
  diagnosis.model_uncertainty: {lateral: 0.3, longitudinal: 0.35, control: 0.15}
  diagnosis.bias_sigma: {U_fps2: 0.5, W_fps2: 5.0, Q_radps2: 0.2}
  diagnosis.bias_tau_s: 600.0
sampling: {method: mc, n: 4, seed: 27}
vary:
  - {path: mismatch.seed, label: seed, dist: integers, low: 0, high: 2147483647}
laws:
  - {label: longitudinal-30, set: {mismatch.derivatives: {CL_alpha: {scale: 0.7}, Cm_alpha: {scale: 0.7}, Cm_alphadot: {scale: 0.7}, Cm_q: {scale: 0.7}, CD_alpha: {scale: 0.7}}}}
  - {label: longitudinal+30, set: {mismatch.derivatives: {CL_alpha: {scale: 1.3}, Cm_alpha: {scale: 1.3}, Cm_alphadot: {scale: 1.3}, Cm_q: {scale: 1.3}, CD_alpha: {scale: 1.3}}}}
  - {label: altitude-35000, set: {mismatch.flight_condition: {altitude_ft: 35000.0}}}
  - {label: isa-plus15, set: {mismatch.atmosphere: {delta_T_K: 15.0}}}
report:
  metric: roc.rates.at_1000_per_h.exceedances
  worst: 3
