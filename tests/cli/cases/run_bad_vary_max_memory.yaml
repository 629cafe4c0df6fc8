# run_bad_vary_max_memory.yaml: the study's max-memory is the budget of its parameter study too: 1000
# points (about 4 MB) do not fit 1 MB.
vehicle: {model: quarter2}
dampers:
  soft: {cs: 1500}
analyses:
  vary: {param: ms, from: 300, to: 600, points: 1000, damper: soft}
output: {folder: out, formats: [csv]}
max-memory: 1e6
