# tiny.yaml: the smallest study that still runs every stage of `dampspec run` (reading, a step, the
# report and its CSV, no plots: PLplot's font stack is not ours to fail), for the alloc tests.
title: Allocation test study
vehicle:
  model: quarter2
dampers:
  soft:
    cs: 1500
load_cases:
  step:
    step: 0.05
    duration: 0.5
    rate: 100
analyses:
  modes: true
  step: {load_case: step}
output:
  folder: out
  formats: [csv]
