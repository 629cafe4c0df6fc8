# the CLI text form of a damper side (review of issue 6: was refused) and cs as before
vehicle: {model: quarter2}
dampers:
  knee:
    rebound: "3000,1200,0.1"
    compression: 1500,800,0.05
  linear: {cs: 2113.62}
load_cases: {kerb: {step: 0.05, duration: 2, substeps: 2, input-order: 3}}
analyses: {step: {load_case: kerb}}
output: {formats: [csv]}
