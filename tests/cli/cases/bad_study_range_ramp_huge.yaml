# bad_study_range_ramp_huge.yaml: a ramp of 1e300 s
vehicle: {model: quarter2}
dampers:
  soft: {cs: 1500}
load_cases:
  s:
    step: 0.05
    ramp: 1e300
analyses:
  step: {load_case: s}
