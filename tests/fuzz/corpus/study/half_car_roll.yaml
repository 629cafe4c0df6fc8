# half_car_roll.yaml: the thesis's half-car roll study (section 3.6, Table A.1): an anti-phase sweep on
# the left and right wheels excites roll without bounce. Modes, frequency response, the roll sectors.
#   dampspec run examples/half_car_roll.yaml -o roll-out
# Units are SI: kg, kg m^2, N/m, N s/m, N m/rad, m, m/s, s, Hz.
title: Half car in roll, linear against asymmetric knee damper
vehicle:
  model: half-roll
  m: 878.76      # sprung mass [kg]
  ix: 820        # roll inertia [kg m^2] (the thesis table calls it I_y)
  m1: 42.27      # left unsprung mass [kg]
  m2: 42.27      # right unsprung mass [kg]
  k: 22589.2     # spring rate per side [N/m]
  kt: 200000     # tyre stiffness [N/m]
  b1: 0.7        # CoG to left wheel [m]
  b2: 0.7        # CoG to right wheel [m]
  kr: 0          # anti-roll bar [N m/rad]: excluded, as in the thesis
dampers:
  linear:
    cs: 2113.62
  asymmetric_knee:
    rebound: {ls: 2536.344, hs: 1268.172, knee: 0.1}
    compression: {ls: 1690.896, hs: 1268.172, knee: 0.1}
load_cases:
  roll_sweep:
    sweep: 0.2:15:60
    sweep-law: log
    velocity: 0.05
    phase: anti     # right wheel gets -y: pure roll input (thesis Fig. 3.14)
    duration: 62
    rate: 200
  bump:
    step: 0.03
    duration: 3
analyses:
  modes: true
  frf: {fmin: 0.2, fmax: 20, points: 200, phase: anti}   # roll response per unit anti-phase road height
  step: {load_case: bump}
  sweep: {load_case: roll_sweep, bands: [0, 1, 3, 8, 15]}
output:
  folder: roll-out
  formats: [png, svg, csv]
