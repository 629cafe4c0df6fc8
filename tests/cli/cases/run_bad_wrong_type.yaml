vehicle: {model: quarter2, ks: stiff}
dampers: {a: {cs: 2000}}
analyses: {modes: true}
