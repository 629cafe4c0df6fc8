vehicle: {model: quarter2}
dampers: {ref: {cs: 2113.62}}
analyses:
  match: {damper: ref, verify: true}
