vehicle: {model: quarter2}
dampers: {a: {cs: 2000}}
load_cases:
  s: {sweep: 0.5:5:10, velocity: 0.1, rate: 20}
analyses:
  modes: true
  sweep: {load_case: s, bands: [0, 1, 3, 8, 15]}
