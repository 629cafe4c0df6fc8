#!/usr/bin/env python3
# doe_and_compare_gen.py: writes the expected values of the golden cases doe_quarter1_closed_form and
# compare_quarter1_closed_form, independently of libdampspec: the step response of the 1-DoF car
# (c s + k)/(m s^2 + c s + k) in closed form, x/A = 1 - exp(-s t) (cos(wd t) - (s/wd) sin(wd t)) with
# s = c/(2m), wd = sqrt(k/m - s^2), whose first maximum is at wd t_p = atan2(2 s wd, s^2 - wd^2); then
# the two-level effects mean(+1) - mean(-1) from the corner values (runs in Yates order).
# For a sweep, the peak of the 1-DoF transmissibility |T(f)| = |(k + i c w)/(k - m w^2 + i c w)| and its
# frequency, by golden-section search on [0.5, 1.5] Hz.
# Run: python3 tests/cli/cases/doe_and_compare_gen.py   (not run by CI; re-run after changing a case)
# SPDX-License-Identifier: MIT
import json
import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
TOOL = "tests/cli/cases/doe_and_compare_gen.py (Python %d.%d, closed-form 1-DoF step peak)" % sys.version_info[:2]
A = 0.05


def peak(m, k, c, a=A):
    """Peak of the step of height a (any sign: the response is a times the unit step's)."""
    s = c / (2.0 * m)
    wd = math.sqrt(k / m - s * s)
    tp = math.atan2(2.0 * s * wd, s * s - wd * wd) / wd
    x = a * (1.0 - math.exp(-s * tp) * (math.cos(wd * tp) - (s / wd) * math.sin(wd * tp)))
    return x, tp


def overshoot(m, k, c):
    return 100.0 * (peak(m, k, c)[0] - A) / A


def write(name, obj):
    obj["_provenance"] = TOOL
    with open(os.path.join(HERE, name + ".expected.json"), "w") as f:
        json.dump(obj, f, indent=1)
        f.write("\n")


# DoE: factors ms 450:520 kg (fastest) and ks 18000:21000 N/m, linear c = 1733 N s/m.
C = 1733.0
levels = {"ms": (450.0, 520.0), "ks": (18000.0, 21000.0)}
runs = []
for r in range(4):
    ms = levels["ms"][r & 1]
    ks = levels["ks"][(r >> 1) & 1]
    coded = [1 if r & 1 else -1, 1 if r & 2 else -1]
    runs.append({"coded": [coded[0], coded[1], coded[0] * coded[1]], "values": {"ms": ms, "ks": ks},
                 "responses": {"body.overshoot_pct": overshoot(ms, ks, C), "body.peak": peak(ms, ks, C)[0]}})
effects = {}
for resp in ("body.overshoot_pct", "body.peak"):
    y = [run["responses"][resp] for run in runs]
    e = []
    for col, name in enumerate(("MS", "KS", "MS*KS")):
        plus = [y[r] for r in range(4) if runs[r]["coded"][col] > 0]
        minus = [y[r] for r in range(4) if runs[r]["coded"][col] < 0]
        e.append((name, sum(plus) / 2.0 - sum(minus) / 2.0))
    big = max(abs(v) for _, v in e)
    order = sorted(range(3), key=lambda i: (-abs(e[i][1]), i))
    effects[resp] = [{"column": e[i][0], "effect": e[i][1], "magnitude": abs(e[i][1]),
                      "normalised": abs(e[i][1]) / big, "rank": rank + 1} for rank, i in enumerate(order)]
write("doe_quarter1_closed_form", {"model": "quarter1", "columns": ["MS", "KS", "MS*KS"], "runs": runs,
                                    "effects": effects})

# Compare: three linear dampers on the quarter1 car of the simulate golden (m 512.7 kg, k 19350 N/m).
M, K = 512.7, 19350.0
dampers = [("soft", 1300.0), ("mid", 1733.0), ("firm", 2600.0)]
rows = []
for key in ("overshoot_pct", "peak"):
    vals = {n: (overshoot(M, K, c) if key == "overshoot_pct" else peak(M, K, c)[0]) for n, c in dampers}
    base = vals["soft"]
    rel = {n: 100.0 * (abs(v) - abs(base)) / abs(base) for n, v in vals.items()}  # of the magnitude
    best = min(vals, key=lambda n: abs(vals[n]))
    rows.append({"name": "body." + key, "best_rule": "lower", "values": vals, "relative_pct": rel, "best": best})
write("compare_quarter1_closed_form", {"model": "quarter1", "metrics": rows})

# Compare over two load cases: "kerb" is the single case above (so its rows equal that run's), "dip" a
# step of -0.02 m recorded for 2 s; overshoot does not depend on the step height, the peak is -0.02 m
# times the unit step's (signed), and its change relative to the baseline is that of its magnitude,
# 100 (|v| - |baseline|) / |baseline| (a best_rule "lower" row).
cases = []
for case, a in (("kerb", A), ("dip", -0.02)):
    crow = []
    for key in ("overshoot_pct", "peak"):
        vals = {n: (overshoot(M, K, c) if key == "overshoot_pct" else peak(M, K, c, a)[0]) for n, c in dampers}
        base = vals["soft"]
        # best_rule "lower" (smallest |value|): the relative change is that of the magnitude.
        rel = {n: 100.0 * (abs(v) - abs(base)) / abs(base) for n, v in vals.items()}
        best = min(vals, key=lambda n: abs(vals[n]))
        crow.append({"name": "body." + key, "best_rule": "lower", "values": vals, "relative_pct": rel, "best": best})
    cases.append({"name": case, "input": {"kind": "step", "amplitude": a, "ramp": 0.0,
                                          "duration": 3.0 if case == "kerb" else 2.0, "rate": 100000.0},
                  "metrics": crow})
write("compare_two_load_cases_closed_form", {"model": "quarter1", "load_cases": cases})


def transmissibility(m, k, c, f):
    w = 2.0 * math.pi * f
    return abs(complex(k, c * w) / complex(k - m * w * w, c * w))


def peak_transmissibility(m, k, c, lo=0.5, hi=1.5):
    g = (math.sqrt(5.0) - 1.0) / 2.0
    a, b = lo, hi
    for _ in range(200):
        x1, x2 = b - g * (b - a), a + g * (b - a)
        if transmissibility(m, k, c, x1) > transmissibility(m, k, c, x2):
            b = x2
        else:
            a = x1
    f = 0.5 * (a + b)
    return transmissibility(m, k, c, f), f


# A step and a sweep as two load cases: the step's overshoot (closed form above), the sweep's peak
# |x_s / y| in 0.5-1.5 Hz and its frequency (the analytic transmissibility peak).
sweep_rows = []
for key in ("peak", "peak_hz"):
    vals = {n: peak_transmissibility(M, K, c)[0 if key == "peak" else 1] for n, c in dampers}
    row = {"name": "body_displacement.%s@0.5:1.5" % key, "best_rule": "lower" if key == "peak" else "none",
           "values": vals}
    row["best"] = min(vals, key=lambda n: abs(vals[n])) if key == "peak" else None
    sweep_rows.append(row)
kerb = cases[0]["metrics"][0]
# A sweep given without a duration records T + ceil(30 / sigma) s, sigma = c / (2 m) the decay rate of the
# most lightly damped candidate (the 1-DoF pole), so every damper's response rings out.
SWEEP_DURATION = 40.0 + math.ceil(30.0 / min(c / (2.0 * M) for n, c in dampers))
write("compare_load_step_and_sweep_closed_form", {"model": "quarter1", "load_cases": [
    {"name": "kerb", "input": {"kind": "step", "amplitude": A, "duration": 3.0, "rate": 100000.0}, "metrics": [kerb]},
    {"name": "washboard", "input": {"kind": "sweep", "f0_hz": 0.3, "f1_hz": 5.0, "sweep_time": 40.0, "law": "log",
                                    "velocity": 0.1, "duration": SWEEP_DURATION, "rate": 200.0}, "metrics": sweep_rows}]})
# The same sweep as the one INPUT of the old form (--sweep ... --velocity ...): the same truth.
write("compare_sweep_closed_form", {"model": "quarter1", "input": {"kind": "sweep", "f0_hz": 0.3, "f1_hz": 5.0,
                                    "sweep_time": 40.0, "law": "log", "velocity": 0.1, "duration": SWEEP_DURATION,
                                    "rate": 200.0}, "metrics": sweep_rows})
