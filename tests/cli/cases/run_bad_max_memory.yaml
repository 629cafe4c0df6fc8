# run_bad_max_memory.yaml: max-memory lowers the one budget; the 30 s step at 100 kHz no longer fits.
title: A step of 30 s at 100 kHz against a 1 MB budget
vehicle:
  model: quarter2
dampers:
  soft:
    cs: 1500
load_cases:
  step:
    step: 0.05
    duration: 30
    rate: 100000
analyses:
  modes: true
  step: {load_case: step}
output:
  folder: out
  formats: [csv]
max-memory: 1e6
