title: x
vehicle: {model: half-roll, kr: 0}
dampers:
  a: {rebound: [3000, 1100, 0.08], compression: 1800}
load_cases:
  s: {sweep: 0.5:15:20, velocity: 0.1}
analyses:
  doe: {load_case: s, ls: [1500, 3500]}
