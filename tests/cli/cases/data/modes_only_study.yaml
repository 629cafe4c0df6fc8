vehicle: {model: quarter2}
dampers: {a: {cs: 2113.62}}
analyses: {modes: true}
output: {formats: [csv]}
