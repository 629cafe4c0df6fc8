vehicle:
  model: quarter2
  ms: [1, 2
dampers: {a: {cs: 2000}}
analyses: {modes: true}
