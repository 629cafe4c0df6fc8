# bad_study_range_damper_cs_huge.yaml: a slope of 1e300 N s/m
vehicle: {model: quarter2}
dampers:
  soft:
    cs: 1e300
analyses: {modes: true}
