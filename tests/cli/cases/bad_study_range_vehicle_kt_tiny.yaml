# bad_study_range_vehicle_kt_tiny.yaml: a tyre of 1e-300 N/m
vehicle:
  model: quarter2
  kt: 1e-300
dampers:
  soft: {cs: 1500}
analyses: {modes: true}
