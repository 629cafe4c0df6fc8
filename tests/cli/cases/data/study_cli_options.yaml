# The analysis options a study takes with the CLI's names: frf freq (--freq), sweep window/overlap/detrend
# (--window --overlap --detrend), match new-ms (--new-ms).
vehicle: {model: quarter2}
dampers:
  linear: {cs: 2113.62}
load_cases:
  sweep: {sweep: 0.5:5:10, velocity: 0.1, duration: 11, rate: 100}
analyses:
  frf: {freq: [0.5, 1.25, 10]}
  sweep: {load_case: sweep, bands: [0.5, 2, 5], estimator: welch, nfft: 256, window: hamming, overlap: 0.25, detrend: mean}
  match: {new-ms: 527.256}
output: {folder: out, formats: [csv]}
