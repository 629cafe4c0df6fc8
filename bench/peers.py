#!/usr/bin/python3
# peers.py: dampspec beside a general-purpose peer on the same problems: the 200 s log sweep (0.1-20 Hz,
# constant velocity 0.3 m/s, 1 kHz output, 10 s ring-out) of the 2-DoF reference car with the knee curve
# 3000,1200,0.1 / 1500,600,0.1, and the thesis's 2^3 sweep DoE (hs 500:2000, ls 1500:4000, knee 0.05:0.15
# on rebound 2113.62,1000,0.1), in scipy's solve_ivp (RK45 and LSODA, rtol 1e-6), each timed as a median,
# with the ratio to dampspec and the largest difference of the result. Called by bench/peers.
# Usage: bench/peers.py DAMPSPEC [--quick]   (--quick: a 20 s sweep and one repetition, to try it out)
# SPDX-License-Identifier: MIT
import json
import math
import statistics
import subprocess
import sys
import time

try:
    import numpy as np
    import scipy
    from scipy.integrate import solve_ivp
except ImportError:
    print("bench/peers: skipped: scipy is not installed here (Debian: apt install python3-scipy)")
    sys.exit(0)

MS, MU, KS, KT, CT = 439.38, 42.27, 22589.2, 200000.0, 352.27
F0, F1, VEL, RATE, TAIL = 0.1, 20.0, 0.3, 1000.0, 10.0


def knee_force(side_r, side_c):
    (lr, hr, kr), (lc, hc, kc) = side_r, side_c

    def F(v):
        if v >= 0.0:
            return lr * v if v <= kr else lr * kr + hr * (v - kr)
        s = -v
        return -(lc * s if s <= kc else lc * kc + hc * (s - kc))
    return F


def sweep_road(T):
    L = math.log(F1 / F0) / T

    def road(t):
        if t < 0.0 or t > T:
            return 0.0, 0.0
        em1 = math.expm1(L * t)
        f = F0 + F0 * em1
        phi = 2.0 * math.pi * F0 * em1 / L
        c = VEL / (2.0 * math.pi)
        A, Ad = c / f, -c * L * f / (f * f)
        w = 2.0 * math.pi * f
        return A * math.sin(phi), Ad * math.sin(phi) + A * w * math.cos(phi)
    return road


def rhs_of(F, road):
    def rhs(t, x):
        xs, xu, vs, vu = x
        y, yd = road(t)
        fd = F(vs - vu)
        spring = KS * (xs - xu)
        tyre = KT * (y - xu) + CT * (yd - vu)
        return [vs, vu, (-spring - fd) / MS, (spring + fd + tyre) / MU]
    return rhs


def peer_run(method, F, T):
    road = sweep_road(T)
    n = int(round((T + TAIL) * RATE)) + 1
    t_eval = np.arange(n) / RATE
    # The sweep starts from rest with a road-rate jump at 0 (a tyre-damping impulse): atol small against
    # the millimetres of the response, so rtol governs.
    sol = solve_ivp(rhs_of(F, road), (0.0, t_eval[-1]), [0.0, 0.0, 0.0, 0.0], method=method, t_eval=t_eval,
                    rtol=1e-6, atol=1e-9)
    if not sol.success:
        raise RuntimeError(sol.message)
    return sol.t, sol.y, sol.nfev


def band_rms(t, x, T, lo, hi):
    """RMS of x over the samples whose sweep frequency lies in [lo, hi) (dampspec's time_rms)."""
    L = math.log(F1 / F0) / T
    f = np.where(t <= T, F0 * np.exp(L * t), np.nan)
    sel = (f >= lo) & (f < hi)
    return float(np.sqrt(np.mean(x[sel] ** 2)))


def timed(fn, reps):
    ts, out = [], None
    for _ in range(reps):
        t0 = time.perf_counter()
        out = fn()
        ts.append(time.perf_counter() - t0)
    return statistics.median(ts), out


def dampspec_json(exe, args):
    r = subprocess.run([exe] + args + ["--json"], stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, check=True)
    return json.loads(r.stdout)


def main():
    if len(sys.argv) < 2:
        print("usage: bench/peers.py DAMPSPEC [--quick]")
        return 2
    exe, quick = sys.argv[1], "--quick" in sys.argv[2:]
    T = 20.0 if quick else 200.0
    reps_ds, reps_peer = (3, 1) if quick else (5, 1)
    print("bench/peers: dampspec vs scipy %s solve_ivp (RK45, LSODA; rtol 1e-6, atol 1e-9), median times%s"
          % (scipy.__version__, " (--quick: 20 s sweep)" if quick else ""))

    # ---- one sweep ----
    knee = knee_force((3000.0, 1200.0, 0.1), (1500.0, 600.0, 0.1))
    sweep_args = ["simulate", "--sweep", "%g:%g:%g" % (F0, F1, T), "--velocity", str(VEL), "--rebound",
                  "3000,1200,0.1", "--compression", "1500,600,0.1", "--duration", "%g" % (T + TAIL)]
    t_ds, doc = timed(lambda: dampspec_json(exe, sweep_args), reps_ds)
    ref_max = doc["summary"]["body_displacement"]["max"]
    ref_rms = doc["summary"]["body_displacement"]["rms"]
    print("\nsweep %g s + %g s ring-out, knee curve, %d samples:" % (T, TAIL, int((T + TAIL) * RATE) + 1))
    print("  %-8s %10.3f s" % ("dampspec", t_ds))
    for method in ("RK45", "LSODA"):
        t_p, (t, y, nfev) = timed(lambda: peer_run(method, knee, T), reps_peer)
        xs = y[0]
        rms = float(np.sqrt(np.mean(xs ** 2)))
        print("  %-8s %10.3f s  = %7.1f x dampspec   (%d RHS evaluations; body displacement max %.6g vs %.6g, "
              "RMS differs by %.1e relative)" % (method, t_p, t_p / t_ds, nfev, float(xs.max()), ref_max,
                                                   abs(rms / ref_rms - 1.0)))

    # ---- 2^3 DoE ----
    base = (2113.62, 1000.0, 0.1)
    doe_args = ["doe", "--sweep", "%g:%g:%g" % (F0, F1, T), "--velocity", str(VEL), "--rebound",
                "%g,%g,%g" % base, "--factor", "hs=500:2000", "--factor", "ls=1500:4000", "--factor",
                "knee=0.05:0.15", "--response", "wheel_displacement.time_rms@8:15", "--threads", "1"]
    t_dsd, ddoc = timed(lambda: dampspec_json(exe, doe_args), reps_ds)
    print("\n2^3 DoE (hs, ls, knee on rebound %g,%g,%g), response wheel_displacement.time_rms@8:15:" % base)
    print("  %-8s %10.3f s (1 thread)" % ("dampspec", t_dsd))
    key = "wheel_displacement.time_rms@8:15"
    runs = ddoc["runs"]
    ref = [r["responses"][key] for r in runs]
    for method in ("RK45", "LSODA"):
        def doe():
            vals = []
            for r in runs:  # dampspec's run order and factor values; both directions take the factors
                v = r["values"]
                F = knee_force((v["ls"], v["hs"], v["knee"]), (v["ls"], v["hs"], v["knee"]))
                t, y, _ = peer_run(method, F, T)
                vals.append(band_rms(t, y[1], T, 8.0, 15.0))
            return vals
        t_p, vals = timed(doe, 1)
        diff = max(abs(a / b - 1.0) for a, b in zip(vals, ref)) if ref else float("nan")
        print("  %-8s %10.3f s  = %7.1f x dampspec   (responses differ by at most %.1e relative)"
              % (method, t_p, t_p / t_dsd, diff))
    return 0


if __name__ == "__main__":
    sys.exit(main())
