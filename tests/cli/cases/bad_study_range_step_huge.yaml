# bad_study_range_step_huge.yaml: a step of 1e300 m
vehicle: {model: quarter2}
dampers:
  soft: {cs: 1500}
load_cases:
  s:
    step: 1e300
analyses:
  step: {load_case: s}
