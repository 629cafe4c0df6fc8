# dyno_table.yaml: a measured (tabulated) damper against its linear equivalent, a parameter study of
# the sprung mass, matching for a lighter and a heavier car, and a DoE of knee curves on a road bump.
#   dampspec run examples/dyno_table.yaml -o dyno-out
# Units are SI. Table and profile paths are relative to this file.
title: Dyno curve vs linear equivalent, with matching and a bump DoE
vehicle:
  model: quarter2
dampers:
  dyno:
    table: dyno_table.csv      # velocity [m/s], force [N]
  linear_equivalent:
    cs: 3400                   # slope of the dyno curve at v = 0 (mean of 3800 rebound, 3000 compression)
load_cases:
  step_3cm:
    step: 0.03
    ramp: 0.02
    duration: 3
  bump:
    profile: bump_profile.csv  # time [s], height [m]
    duration: 3
    rate: 1000
analyses:
  modes: true
  step: {load_case: step_3cm}
  vary: {param: ms, from: 300, to: 600, points: 13, damper: linear_equivalent}
  match: {damper: linear_equivalent, mass-ratio: [0.8, 1.0, 1.25], method: 2dof}
  doe:
    load_case: bump
    ls: [1500, 3500]
    hs: [500, 1500]
    knee: [0.05, 0.15]
output:
  folder: dyno-out
