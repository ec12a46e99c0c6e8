name: glr-false-alarms-mismatch-robust-long
description: >-
  glr-false-alarms-mismatch-robust over long flight (docs/fdi.md "False alarms over hours"): 600 s
  flights, 3 seeds, on the nominal plant and the six shipped mismatch sets: 3.5 flight hours,
  less the warm-up. The robust GLR configuration of docs/fdi.md: the diagnoser's stated model
  uncertainty (lateral ±30 %, longitudinal ±35 %, control ±15 %) and bias states on U̇, Ẇ, Q̇ —
  the user's statement of how wrong its model may be, never read from the plant's mismatch.
  Fault-free, moderate air, no manoeuvre.
scenario: base/glr-quiet.yaml
set:
  faults: []
  duration_s: 600.0
  diagnosis.model_uncertainty: {lateral: 0.3, longitudinal: 0.35, control: 0.15}
  diagnosis.bias_sigma: {U_fps2: 0.5, W_fps2: 5.0, Q_radps2: 0.2}
  diagnosis.bias_tau_s: 600.0
sampling: {method: mc, n: 3, seed: 33}
vary:
  - {path: mismatch.seed, label: seed, dist: integers, low: 0, high: 2147483647}
laws:
  - {label: lateral-30, set: {mismatch.derivatives: {CY_beta: {scale: 0.7}, Cl_beta: {scale: 0.7}, Cl_p: {scale: 0.7}, Cl_r: {scale: 0.7}, Cn_beta: {scale: 0.7}, Cn_p: {scale: 0.7}, Cn_r: {scale: 0.7}}}}
  - {label: lateral+30, set: {mismatch.derivatives: {CY_beta: {scale: 1.3}, Cl_beta: {scale: 1.3}, Cl_p: {scale: 1.3}, Cl_r: {scale: 1.3}, Cn_beta: {scale: 1.3}, Cn_p: {scale: 1.3}, Cn_r: {scale: 1.3}}}}
  - {label: longitudinal-20, set: {mismatch.derivatives: {CL_alpha: {scale: 0.8}, Cm_alpha: {scale: 0.8}, Cm_alphadot: {scale: 0.8}, Cm_q: {scale: 0.8}, CD_alpha: {scale: 0.8}}}}
  - {label: longitudinal+20, set: {mismatch.derivatives: {CL_alpha: {scale: 1.2}, Cm_alpha: {scale: 1.2}, Cm_alphadot: {scale: 1.2}, Cm_q: {scale: 1.2}, CD_alpha: {scale: 1.2}}}}
  - {label: mass+15, set: {mismatch.mass: {mass_scale: 1.15, Ixx_scale: 1.15, Iyy_scale: 1.15, Izz_scale: 1.15, Ixz_scale: 1.15}}}
  - {label: cg-aft-10, set: {mismatch.mass: {cg_shift_mac: 0.10}}}
report:
  metric: roc.rates.at_1000_per_h.exceedances
  worst: 3
