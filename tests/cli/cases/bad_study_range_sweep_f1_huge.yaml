# bad_study_range_sweep_f1_huge.yaml: a sweep to 1e9 Hz
vehicle: {model: quarter2}
dampers:
  soft: {cs: 1500}
load_cases:
  s:
    sweep: '0.5:1e9:10'
    velocity: 0.1
analyses: {modes: true}
