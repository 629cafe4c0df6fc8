# bad_study_range_damper_knee_tiny.yaml: a knee at 1e-300 m/s
vehicle: {model: quarter2}
dampers:
  soft:
    rebound: [3000, 1000, 1e-300]
analyses: {modes: true}
