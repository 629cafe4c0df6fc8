# run_bad_compare_max_memory.yaml: the study's max-memory is the budget of its comparison too: a 10 s step
# at 100 kHz (0.12 GB a run) does not fit 10 MB.
vehicle: {model: quarter2}
dampers:
  soft: {cs: 1500}
  firm: {cs: 2500}
load_cases:
  kerb: {step: 0.05, duration: 10, rate: 100000}
analyses:
  compare: {load_case: kerb}
output: {folder: out, formats: [csv]}
max-memory: 1e7
