# bad_study_range_velocity_huge.yaml: a sweep velocity of 1e300 m/s
vehicle: {model: quarter2}
dampers:
  soft: {cs: 1500}
load_cases:
  s:
    sweep: '0.5:15:10'
    velocity: 1e300
analyses: {modes: true}
