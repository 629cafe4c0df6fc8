# bad_study_range_amplitude_huge.yaml: a sweep amplitude of 1e300 m
vehicle: {model: quarter2}
dampers:
  soft: {cs: 1500}
load_cases:
  s:
    sweep: '0.5:15:10'
    amplitude: 1e300
analyses: {modes: true}
