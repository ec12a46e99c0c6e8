name: diagnosis-delay-turbulence
description: >-
  How late may the diagnosis come, in how rough air? A grid of the diagnosis delay t_fdi (from
  the rudder loss to the accommodation's start) against the MIL-F-8785C turbulence severity (the
  Dryden model on the native plant), each cell flown with 4 turbulence seeds, by NPA and by the
  nominal law kept (none). The seeds are drawn from the campaign seed, the same at every cell.
scenario: base/rudder-loss.yaml
set:
  # in turbulence judge the recovery band on each signal's 5 s RMS (docs/mismatch.md)
  criteria.recovery.window_s: 5.0
compare: [none, npa]
sampling: {method: mc, n: 4, seed: 8}
vary:
  - {path: accommodation.t_fdi_s, label: t_fdi_s, dist: grid, values: [0.25, 0.5, 1.0, 2.0, 4.0]}
  - {path: mismatch.turbulence.severity, label: turbulence, dist: grid, values: [light, moderate, severe]}
  - {path: mismatch.seed, label: seed, dist: integers, low: 0, high: 2147483647}
report:
  metric: post_fault.cost_J
  maps:
    - [t_fdi_s, turbulence]
  cdf: [post_fault.cost_J, abs(post_fault.peaks.phi_rad.value), abs(post_fault.peaks.beta_rad.value)]
