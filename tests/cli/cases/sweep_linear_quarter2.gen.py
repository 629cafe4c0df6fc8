#!/usr/bin/env python3
# sweep_linear_quarter2.gen.py: writes sweep_linear_quarter2.expected.json and .tol, the golden case of
# `dampspec sweep` on the linear reference quarter car: per band, the peak of |H| over the estimate's
# frequency bins and the RMS of |H| over them, from the closed-form 2-DoF transmissibility (thesis
# eqs. 2.2-2.3, Cramer's rule, plain Python complex arithmetic), on the same bin grid the sweep estimate
# uses (k rate / N, N the smallest 2^a 3^b 5^c 7^d >= the record length). Not run by the tests.
# SPDX-License-Identifier: MIT
import json, math, os

ms, mu, ks, kt, ct, cs = 439.38, 42.27, 22589.2, 200000.0, 352.27, 2113.62
rate, duration, f0, f1 = 1000.0, 210.0, 0.1, 20.0
bands = [(0.0, 1.0), (1.0, 3.0), (3.0, 8.0), (8.0, 15.0)]

def smooth(n):
    m = n
    while True:
        r = m
        for p in (2, 3, 5, 7):
            while r % p == 0:
                r //= p
        if r == 1:
            return m
        m += 1

def response(f):
    s = 2j * math.pi * f
    a11 = ms * s * s + cs * s + ks
    a12 = -(cs * s + ks)
    a22 = mu * s * s + (cs + ct) * s + ks + kt
    b2 = ct * s + kt
    det = a11 * a22 - a12 * a12
    xs, xu = -a12 * b2 / det, a11 * b2 / det
    return {"body_displacement": abs(xs), "body_acceleration": abs(s * s * xs),
            "wheel_displacement": abs(xu), "wheel_acceleration": abs(s * s * xu), "travel": abs(xs - xu),
            "tyre_force": abs(b2 * (1 - xu))}

n = int(math.floor(duration * rate + 1e-9)) + 1
N = smooth(n)
df = rate / N
k_lo, k_hi = math.ceil(f0 / df - 1e-9), math.floor(f1 / df + 1e-9)
freqs = [k * df for k in range(k_lo, k_hi + 1)]
resp = [response(f) for f in freqs]
channels = ["body_displacement", "body_acceleration", "wheel_displacement", "wheel_acceleration", "travel",
            "tyre_force"]
out_bands = []
spread = {}
for lo, hi in bands:
    idx = [i for i, f in enumerate(freqs) if lo <= f < hi]
    peak, srms = {}, {}
    for c in channels:
        best = max(idx, key=lambda i: resp[i][c])
        peak[c] = {"mag": resp[best][c], "f_hz": freqs[best]}
        # Bins whose |H| is within twice the estimate's tolerance of the maximum could be picked instead.
        tol = 2 * 1e-4
        near = [freqs[i] for i in idx if resp[i][c] >= resp[best][c] * (1 - 2 * tol)]
        spread[(len(out_bands), c)] = max(abs(f - freqs[best]) for f in near) + 1.01 * df
        srms[c] = math.sqrt(sum(resp[i][c] ** 2 for i in idx) / len(idx))
    out_bands.append({"lo_hz": lo, "hi_hz": hi, "spectral_rms": srms, "peak": peak,
                      "damper_regions": {"hs_rebound": 0, "hs_compression": 0}})
expected = {
    "_provenance": "tests/cli/cases/sweep_linear_quarter2.gen.py: closed-form quarter-car |H| on the sweep "
                   "estimate's bins (N = %d, df = %.9g Hz); a linear damper never leaves the low-speed region" % (N, df),
    "model": "quarter2",
    "input": {"kind": "sweep", "samples": n},
    "tfestimate": {"estimator": "sweep", "input": "road"},
    "bands": out_bands,
    "knee_crossings": [],
    "leaves_low_speed": {"t": None, "crossings": 0},
}
here = os.path.dirname(os.path.abspath(__file__))
with open(os.path.join(here, "sweep_linear_quarter2.expected.json"), "w") as fh:
    json.dump(expected, fh, indent=2)
    fh.write("\n")
with open(os.path.join(here, "sweep_linear_quarter2.tol"), "w") as fh:
    fh.write("# The swept-sine estimate of the simulated linear car (jumps declared, tyre-damping impulse added)\n"
             "# matches the closed form to <= 3.6e-5 in every channel (second-order sampling terms, measured in\n"
             "# test_spectral): 1e-4 on every |H| value.\n"
             "rtol 1e-4\n")
    fh.write("# A peak's frequency is a bin: on a flat maximum the estimate may pick any bin whose closed-form |H|\n"
             "# lies within twice its tolerance of the maximum; atol = the farthest such bin, plus one bin.\n")
    for b in range(len(bands)):
        for c in channels:
            fh.write("at bands[%d].peak.%s.f_hz atol %.6g\n" % (b, c, spread[(b, c)]))
