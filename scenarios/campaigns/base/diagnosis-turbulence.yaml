name: campaign-diagnosis-turbulence
description: >-
  The base of the diagnosis-turbulence campaigns: scenarios/fdi/tuned-rudder-loss-turbulence.yaml
  shortened to 30 s (rudder lost at 10 s, yaw-rate doublet from 10.5 s, exact nonlinear plant,
  MIL-F-8785C turbulence and the fdi sensors' noise), the diagnosis made by the estimator tuned
  for its sensors and designed for moderate turbulence. The campaigns vary the plant's air and
  seed, and whether the rudder fails (faults[0].eta = 1 is no fault), never the estimator's design.
plant:
  type: nonlinear
model:
  sdc_variant: consistent
controller:
  law: fpre
  Q_outputs: [1.0e-4, 10.0, 10.0, 100.0]
  R: [1.0, 1.0, 1.0]
  backend: compiled
  rate_hz: 60.0
accommodation:
  strategy: npa
  t_fdi_s: 1.0
  t_e_s: 0.5
  tolerance: 1.0e-05
  max_iter: 50
faults:
  - surface: rudder
    kind: loss
    eta: 0.0
    time_s: 10.0
initial: {dU_fps: 5.0, V_fps: 5.0, W_fps: 5.0, P_radps: 0.02, Q_radps: 0.01, R_radps: 0.01,
          phi_rad: 0.05}
reference: {kind: doublet, output: R_radps, amplitude: 0.02, time_s: 10.5, width_s: 3.0}
duration_s: 30.0
output:
  figure: false
  steady_window_s: 5.0
mismatch:
  turbulence: {severity: moderate}
  sensors:
    P_radps: {noise_sigma: 0.001}
    Q_radps: {noise_sigma: 0.001}
    R_radps: {noise_sigma: 0.001}
    beta_rad: {noise_sigma: 0.001}
    dalpha_rad: {noise_sigma: 0.001}
    phi_rad: {noise_sigma: 0.001}
    theta_rad: {noise_sigma: 0.001}
    airspeed_fps: {noise_sigma: 0.5}
  seed: 1
diagnosis:
  # the estimator's own design (its sensors' grade, the air it is designed for)
  kind: estimator
  measurement_sigma: {U_fps: 0.5, V_fps: 0.82, W_fps: 0.82, P_radps: 0.001, Q_radps: 0.001,
                      R_radps: 0.001, theta_rad: 0.001, phi_rad: 0.001}
  design_turbulence: {severity: moderate}
  window_s: 2.0
  change_persistence_s: 2.0
  redeclare_dwell_s: 5.0
