name: glr-false-alarms-mismatch
description: >-
  Fault-free flights for the GLR test's false-alarm rate on mismatched plants (docs/fdi.md "ROC
  and delay curves"): the ROC base (no manoeuvre, moderate air, the test set for 0.001 per hour)
  flown 60 s with no fault on the nominal plant and the shipped mismatch sets of
  scenarios/mismatch/ (lateral-directional derivatives ±30 %, longitudinal ±20 %, mass +15 %,
  c.g. 0.10 MAC aft), 4 turbulence/noise seeds. The law arms set the plant's mismatch, not the
  law; the diagnoser is the plain one (no stated model uncertainty).
scenario: base/glr-quiet.yaml
set:
  faults: []
  duration_s: 60.0
sampling: {method: mc, n: 4, seed: 27}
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
  metric: roc.rates.at_1000_per_h.first_alarm_s
  worst: 3
