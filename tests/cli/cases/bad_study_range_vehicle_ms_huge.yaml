# bad_study_range_vehicle_ms_huge.yaml: a sprung mass of 1e308 kg
vehicle:
  model: quarter2
  ms: 1e308
dampers:
  soft: {cs: 1500}
analyses: {modes: true}
