# bad_study_range_damper_spec_huge.yaml: a SPEC with a slope of 1e300 N s/m
vehicle: {model: quarter2}
dampers:
  soft:
    spec: 'rebound:1e300/compression:1500'
analyses: {modes: true}
