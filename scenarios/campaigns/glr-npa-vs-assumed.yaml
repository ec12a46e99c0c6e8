name: glr-npa-vs-assumed
description: >-
  NPA with the GLR diagnoser against NPA with the assumed diagnosis (an oracle: the exact faulty
  model handed over at t_f + 1 s, docs/oracles.md) on the same samples: the shipped
  scenarios/fdi/glr/rudder-loss.yaml (rudder lost at 10 s, yaw-rate doublet from 10.5 s, exact
  plant, the fdi sensors' noise) in light, moderate and severe air, 8 turbulence/noise seeds. The
  law arm "assumed" replaces the diagnosis section; the law, the cost and the criteria are the same.
scenario: ../fdi/glr/rudder-loss.yaml
sampling: {method: mc, n: 8, seed: 24}
vary:
  - {path: mismatch.turbulence.severity, label: turbulence, dist: grid, values: [light, moderate, severe]}
  - {path: mismatch.seed, label: seed, dist: integers, low: 0, high: 2147483647}
laws:
  - {label: assumed, set: {diagnosis: {kind: assumed}, accommodation.t_fdi_s: 1.0}}
report:
  metric: post_fault.cost_J
  worst: 3
  maps:
    - [turbulence, seed]
