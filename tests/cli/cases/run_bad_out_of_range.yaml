vehicle: {model: quarter2}
dampers:
  soft:
    rebound: {ls: 2000, hs: 800, knee: -0.1}
analyses: {modes: true}
