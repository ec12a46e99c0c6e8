name: glr-false-alarms-jsbsim-severe-design
description: >-
  glr-false-alarms-severe-design on the JSBSim DC-8 (docs/fdi.md "On the JSBSim plant"): the
  plain GLR test designed for severe air (its Dryden forming filters at the MIL-F-8785C severe
  intensities), flown 60 s with no fault in severe air on JSBSim, the 4 turbulence/noise seeds of
  glr-false-alarms-severe-design (the same sampling seed), so the same air as its first 60 s on
  the exact plant. The test is set for 0.001 per hour; each run's roc
  section holds its first alarm at every stated rate from there.
scenario: base/glr-quiet.yaml
set:
  faults: []
  duration_s: 60.0
  plant: {type: jsbsim}
  mismatch.turbulence.severity: severe
  diagnosis.design_turbulence: {severity: severe}
sampling: {method: mc, n: 4, seed: 35}
vary:
  - {path: mismatch.seed, label: seed, dist: integers, low: 0, high: 2147483647}
report:
  metric: roc.rates.at_1000_per_h.first_alarm_s
  worst: 3
