vehicle: {model: quarter2}
dampers:
  soft:
    rebond: 2000
analyses: {modes: true}
