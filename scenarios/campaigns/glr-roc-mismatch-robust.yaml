name: glr-roc-mismatch-robust
description: >-
  glr-roc-mismatch with the robust GLR configuration of docs/fdi.md (the diagnoser's stated model
  uncertainty: lateral ±30 %, longitudinal ±35 %, control ±15 %, and bias states on U̇, Ẇ, Q̇ —
  the user's statement of how wrong the diagnoser's model may be, never read from the plant's
  mismatch); otherwise the same samples, arms and faults. The GLR test's ROC and delay on mismatched plants (the shipped sets of scenarios/mismatch/:
  lateral-directional derivatives ±30 %, longitudinal ±20 %), moderate air, a loss of each surface
  (eta 0; eta 1 the fault-free arm) at 10 s with no manoeuvre, 3 seeds. The law arms here set the
  plant's mismatch, not the law: every arm flies the same law, diagnoser and samples.
scenario: base/glr-quiet.yaml
set:
  diagnosis.model_uncertainty: {lateral: 0.3, longitudinal: 0.35, control: 0.15}
  diagnosis.bias_sigma: {U_fps2: 0.5, W_fps2: 5.0, Q_radps2: 0.2}
  diagnosis.bias_tau_s: 600.0
sampling: {method: mc, n: 3, seed: 22}
vary:
  - {path: "faults[0].surface", label: surface, dist: grid, values: [elevator, aileron, rudder]}
  - {path: "faults[0].eta", label: eta, dist: grid, values: [1.0, 0.0]}
  - {path: mismatch.seed, label: seed, dist: integers, low: 0, high: 2147483647}
laws:
  - {label: lateral-30, set: {mismatch.derivatives: {CY_beta: {scale: 0.7}, Cl_beta: {scale: 0.7}, Cl_p: {scale: 0.7}, Cl_r: {scale: 0.7}, Cn_beta: {scale: 0.7}, Cn_p: {scale: 0.7}, Cn_r: {scale: 0.7}}}}
  - {label: lateral+30, set: {mismatch.derivatives: {CY_beta: {scale: 1.3}, Cl_beta: {scale: 1.3}, Cl_p: {scale: 1.3}, Cl_r: {scale: 1.3}, Cn_beta: {scale: 1.3}, Cn_p: {scale: 1.3}, Cn_r: {scale: 1.3}}}}
  - {label: longitudinal-20, set: {mismatch.derivatives: {CL_alpha: {scale: 0.8}, Cm_alpha: {scale: 0.8}, Cm_alphadot: {scale: 0.8}, Cm_q: {scale: 0.8}, CD_alpha: {scale: 0.8}}}}
  - {label: longitudinal+20, set: {mismatch.derivatives: {CL_alpha: {scale: 1.2}, Cm_alpha: {scale: 1.2}, Cm_alphadot: {scale: 1.2}, Cm_q: {scale: 1.2}, CD_alpha: {scale: 1.2}}}}
report:
  metric: roc.rates.at_1_per_h.delay_s
  worst: 3
  maps:
    - [surface, eta]
