vehicle: {model: quarter2}
dampers:
  soft:
    rebound: {ls: 2000, hs: 800}
analyses: {modes: true}
