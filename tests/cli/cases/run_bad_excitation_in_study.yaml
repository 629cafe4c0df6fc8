# run_bad_excitation_in_study.yaml: an excitation the car does not have.
vehicle:
  model: half-roll
dampers:
  linear:
    cs: 2113.62
load_cases:
  pitch_step:
    step: 0.05
    excitation: pitch
analyses:
  modes: true
