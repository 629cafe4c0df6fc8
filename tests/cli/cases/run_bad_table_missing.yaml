vehicle: {model: quarter2}
dampers:
  dyno: {table: run_no_such_dyno.csv}
analyses: {modes: true}
