# full_car.yaml: the thesis car on four corners (--model full), with its front axle nearer the CoG and a
# stiffer rear: modes (bounce, pitch, roll, the wheel modes by axle), frequency response, a bump.
#   dampspec run examples/full_car.yaml -o full-out
# Units are SI: kg, kg m^2, N/m, N s/m, N m/rad, m, m/s, s, Hz.
title: Full car, linear against asymmetric knee damper at every corner
vehicle:
  model: full
  m: 1757.52       # sprung mass [kg]
  ix: 1640         # roll inertia [kg m^2]
  iy: 2400         # pitch inertia [kg m^2]
  a: 1.1           # CoG to front axle [m]
  b: 1.5           # CoG to rear axle [m]
  tf: 1.4          # front track [m]
  tr: 1.4          # rear track [m]
  k-front: 22589.2 # spring per front corner [N/m]
  k-rear: 26000    # spring per rear corner [N/m]
  arb-front: 8000  # front anti-roll bar [N m/rad]
dampers:
  linear:
    cs: 2113.62
  asymmetric_knee:
    rebound: {ls: 2536.344, hs: 1268.172, knee: 0.1}
    compression: {ls: 1690.896, hs: 1268.172, knee: 0.1}
load_cases:
  road_sweep:
    sweep: 0.2:15:60
    velocity: 0.05
    duration: 62
    rate: 200
  bump:
    step: 0.03
    duration: 3
analyses:
  modes: true
  frf: {fmin: 0.2, fmax: 20, points: 200}
  step: {load_case: bump}
  sweep: {load_case: road_sweep, bands: [0, 1, 3, 8, 15]}
output:
  folder: full-out
  formats: [png, csv]
