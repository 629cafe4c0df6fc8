# bad_study_range_damper_hs_huge.yaml: a high-speed slope of 1e300 N s/m
vehicle: {model: quarter2}
dampers:
  soft:
    rebound: {ls: 3000, hs: 1e300, knee: 0.1}
analyses: {modes: true}
