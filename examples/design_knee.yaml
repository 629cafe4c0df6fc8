# design_knee.yaml: design a knee curve for the thesis's reference quarter car (Table 3.2): the body
# damped at zeta 0.3 (v = 0 linearisation), the kerb step's overshoot at most 35 %, the least peak body
# acceleration; then the specification with its tolerance band. Runs in a few seconds:
#   dampspec run examples/design_knee.yaml -o design-out
# Units are SI: kg, N/m, N s/m, m, m/s, s, Hz.
title: Damper design for the reference quarter car
description: >-
  The free variables are the low- and high-speed slopes (both directions, compression half of rebound)
  and the knee velocity; the design is searched on exact simulations of the kerb step.
vehicle:
  model: quarter2
dampers:
  start:
    rebound: [3000, 1200, 0.1]
    compression: [1500, 600, 0.1]
load_cases:
  kerb:
    step: 0.05
    duration: 3
    rate: 1000
analyses:
  design:
    base: start
    free: [ls=1500:6000, hs=400:2500, knee=0.05:0.2]
    targets: ['body.zeta = 0.3 +- 2%', 'kerb.body.overshoot_pct <= 35']
    minimize: kerb.body.peak_acceleration
    budget: 200
output:
  folder: design-out
  formats: [png, csv]
