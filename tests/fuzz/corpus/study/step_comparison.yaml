# step_comparison.yaml: a quick look at three dampers on the thesis's reference quarter car (Table 3.2):
# modes, frequency response and the 0.05 m step (thesis section 3.5). Runs in about a second:
#   dampspec run examples/step_comparison.yaml -o step-out
# Units are SI: kg, N/m, N s/m, m, m/s, s, Hz.
title: Step comparison of a soft, a firm and a knee damper
description: >-
  Three candidate curves on the thesis reference quarter car; the knee curve keeps the firm low-speed
  slope for body control and drops to a soft high-speed slope beyond 0.08 m/s.
vehicle:
  model: quarter2
  ms: 439.38
  mu: 42.27
  ks: 22589.2
  kt: 200000
  ct: 352.27
dampers:
  soft:
    cs: 1500
  firm:
    rebound: 3000
    compression: 1800
  firm_knee:
    rebound: [3000, 1100, 0.08]
    compression: [1800, 900, 0.08]
load_cases:
  step_5cm:
    step: 0.05
    duration: 3
    rate: 1000
analyses:
  modes: true
  frf: {fmin: 0.2, fmax: 25, points: 200}
  step: {load_case: step_5cm}
output:
  folder: step-out
  formats: [png, csv]
