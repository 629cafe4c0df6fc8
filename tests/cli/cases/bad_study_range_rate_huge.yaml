# bad_study_range_rate_huge.yaml: a rate of 1e12 Hz
vehicle: {model: quarter2}
dampers:
  soft: {cs: 1500}
load_cases:
  s:
    step: 0.05
    rate: 1e12
analyses:
  step: {load_case: s}
