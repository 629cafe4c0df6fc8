# run_full_excitation_roll.yaml: a load case's excitation (the CLI's --excitation) on the full car.
title: Full car on a roll step
vehicle:
  model: full
dampers:
  linear:
    cs: 2113.62
  firm:
    cs: 3000
load_cases:
  roll_step:
    step: 0.05
    duration: 2
    excitation: roll
analyses:
  step: {load_case: roll_step}
output:
  formats: [png, csv]
