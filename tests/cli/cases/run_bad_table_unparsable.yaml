vehicle: {model: quarter2}
dampers:
  dyno: {table: run_bad_table_unparsable.csv}
analyses: {modes: true}
