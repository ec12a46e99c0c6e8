name: glr-false-alarms-jsbsim
description: >-
  The GLR test's false alarms on the JSBSim DC-8 (docs/fdi.md "On the JSBSim plant"): the ROC
  base (no manoeuvre, the test set for 0.001 per hour) flown 60 s with no fault on JSBSim, in
  light and moderate air, 4 turbulence/noise seeds per air, with the plain test and with the
  robust configuration of docs/fdi.md (the diagnoser's stated model uncertainty: lateral ±30 %,
  longitudinal ±35 %, control ±15 %, and bias states on U̇, Ẇ, Q̇ — a statement of the user's,
  never read from the plant). JSBSim is the mismatched plant the project ships: its own
  aerodynamics tables, integrator and frame timing against the diagnoser's SDC model.
scenario: base/glr-quiet.yaml
set:
  faults: []
  duration_s: 60.0
  plant: {type: jsbsim}
sampling: {method: mc, n: 4, seed: 37}
vary:
  - {path: mismatch.turbulence.severity, label: turbulence, dist: grid, values: [light, moderate]}
  - {path: mismatch.seed, label: seed, dist: integers, low: 0, high: 2147483647}
laws:  # the base is the plain test
  - {label: robust, set: {diagnosis.model_uncertainty: {lateral: 0.3, longitudinal: 0.35, control: 0.15}, diagnosis.bias_sigma: {U_fps2: 0.5, W_fps2: 5.0, Q_radps2: 0.2}, diagnosis.bias_tau_s: 600.0}}
report:
  metric: roc.rates.at_1000_per_h.exceedances
  worst: 3
