name: campaign-glr-quiet
description: >-
  The base of the GLR ROC campaigns: scenarios/fdi/glr/rudder-loss.yaml (exact nonlinear plant,
  MIL-F-8785C turbulence, the fdi sensors' noise, the GLR test designed for moderate air, NPA from
  its declaration) with no manoeuvre (a constant reference: the fault is seen only through the
  aircraft's own activity, the air and the law's commands), flown 25 s with the fault at 10 s, and
  the test set for 0.001 false alarms per hour so that its recorded alarm level gives the ROC at
  every rate from 0.001 per hour up (metrics.json roc). The campaigns vary the plant (air, seed,
  mismatch) and the fault, never the diagnoser's design.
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
  t_e_s: 0.5
  tolerance: 1.0e-05
  max_iter: 50
faults:
  - {surface: rudder, kind: loss, eta: 0.0, time_s: 10.0}
initial: {dU_fps: 5.0, V_fps: 5.0, W_fps: 5.0, P_radps: 0.02, Q_radps: 0.01, R_radps: 0.01,
          phi_rad: 0.05}
reference: {kind: constant}
duration_s: 25.0
output:
  figure: false
  steady_window_s: 5.0
criteria:
  recovery: {window_s: 5.0}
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
  # the diagnoser's own declaration (its sensors' grade, the air it is designed for)
  kind: glr
  false_alarms_per_hour: 0.001
  measurement_sigma: {U_fps: 0.5, V_fps: 0.82, W_fps: 0.82, P_radps: 0.001, Q_radps: 0.001,
                      R_radps: 0.001, theta_rad: 0.001, phi_rad: 0.001}
  design_turbulence: {severity: moderate}
