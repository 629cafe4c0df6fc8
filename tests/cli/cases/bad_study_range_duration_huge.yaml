# bad_study_range_duration_huge.yaml: a run of 1e300 s
vehicle: {model: quarter2}
dampers:
  soft: {cs: 1500}
load_cases:
  s:
    step: 0.05
    duration: 1e300
analyses:
  step: {load_case: s}
