#!/usr/bin/python3
# equiv_golden.py: writes the expected values of the golden CLI cases for equivalent damping
# (`dampspec damper`, `modes --equivalent`, `frf --quasi-linear`), computed independently of libdampspec:
# c_eq by adaptive quadrature of its definition (scipy.integrate.quad, the curve's kinks as break points),
# modes from the roots of thesis eq. 3.6 (cli_golden.py), the quasi-linear response from the quarter car's
# transfer-function polynomials with the damper velocity amplitude found by a scan and bisection.
# Run: /usr/bin/python3 tests/ref/gen/equiv_golden.py   (needs python3-scipy; not run by CI)
# SPDX-License-Identifier: MIT
import math
import os
import sys

import scipy
from scipy.integrate import quad

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cli_golden as cg  # noqa: E402

TOOL = "tests/ref/gen/equiv_golden.py (Python %d.%d, scipy %s quad)" % (sys.version_info[:2] + (scipy.__version__,))
DATA = os.path.join(cg.CASES, "data")


def write_case(name, args, expected, tol_lines=None, note=""):
    cg.TOOL = TOOL
    cg.write_case(name, args, expected, tol_lines, note)


# ---- curves as lists of (v, F) points, linear between, end slopes extrapolated --------------------
def knee_points(r, c):
    ls_r, hs_r, k_r = r
    ls_c, hs_c, k_c = c
    return [(-10.0, -(ls_c * k_c + hs_c * (10.0 - k_c))), (-k_c, -ls_c * k_c), (0.0, 0.0), (k_r, ls_r * k_r),
            (10.0, ls_r * k_r + hs_r * (10.0 - k_r))]


def table_points(path):
    pts = []
    with open(path) as f:
        for line in f:
            line = line.strip()
            if not line or line.startswith("#") or line.startswith("velocity"):
                continue
            v, F = line.split(",")
            pts.append((float(v), float(F)))
    return pts


def force(pts, v):
    """Linear interpolation; beyond the ends the end pieces continue."""
    if v <= pts[1][0]:
        (v0, f0), (v1, f1) = pts[0], pts[1]
    elif v >= pts[-2][0]:
        (v0, f0), (v1, f1) = pts[-2], pts[-1]
    else:
        for i in range(1, len(pts) - 1):
            if pts[i][0] <= v <= pts[i + 1][0]:
                (v0, f0), (v1, f1) = pts[i], pts[i + 1]
                break
    return f0 + (f1 - f0) * (v - v0) / (v1 - v0)


def kinks(pts):
    return [p[0] for p in pts[1:-1]]


def c_harmonic(pts, V):
    """1/(pi V) int_0^2pi F(V sin th) sin th dth, piece by piece between the kinks in th."""
    th = {0.0, math.pi, 2 * math.pi}
    for b in kinks(pts):
        if b != 0.0 and abs(b) < V:
            a = math.asin(abs(b) / V)
            th |= {a, math.pi - a} if b > 0 else {math.pi + a, 2 * math.pi - a}
    th = sorted(th)
    s = 0.0
    for a, b in zip(th, th[1:]):
        s += quad(lambda t: force(pts, V * math.sin(t)) * math.sin(t), a, b, epsabs=0, epsrel=1e-13, limit=200)[0]
    return s / (math.pi * V)


def c_gaussian(sig, pts):
    L = 15.0 * sig
    edges = sorted({-L, L} | {b for b in kinks(pts) if abs(b) < L})
    s = 0.0
    for a, b in zip(edges, edges[1:]):
        s += quad(lambda v: force(pts, v) * v * math.exp(-0.5 * (v / sig) ** 2) / (sig * math.sqrt(2 * math.pi)),
                  a, b, epsabs=0, epsrel=1e-13, limit=200)[0]
    return s / sig ** 2


def damper_points(pts, levels, kind):
    out = []
    for V in levels:
        c = c_harmonic(pts, V) if kind == "harmonic" else c_gaussian(V, pts)
        out.append({"velocity": V, "c_eq": c, "force_rebound": force(pts, V), "force_compression": force(pts, -V)})
    return out


# ---- quasi-linear response of the quarter car -------------------------------------------------------
def q2_response(c, f):
    s = 2j * math.pi * f
    D, Ns, Nu = cg.quarter2_polys(cg.MS, cg.MU, cg.KS, cg.KT, cg.CT, c)
    xs = cg.peval(Ns, s) / cg.peval(D, s)
    xu = cg.peval(Nu, s) / cg.peval(D, s)
    return xs, xu


def ql_point(pts, f, Y):
    """Smallest V > 0 with V = w Y |x_s - x_u| at c = c_eq(V): a geometric scan, then bisection."""
    w = 2 * math.pi * f

    def g(V):
        c = c_harmonic(pts, V)
        xs, xu = q2_response(c, f)
        return V - w * Y * abs(xs - xu)

    lo, hi = 1e-7, 1e-7
    while g(hi) < 0:
        lo, hi = hi, hi * 1.25
    for _ in range(70):
        mid = 0.5 * (lo + hi)
        if g(mid) < 0:
            lo = mid
        else:
            hi = mid
    V = 0.5 * (lo + hi)
    return V, c_harmonic(pts, V)


def main():
    knee = knee_points((3000.0, 1200.0, 0.1), (1500.0, 600.0, 0.1))
    knee_args = "--rebound 3000,1200,0.1 --compression 1500,600,0.1"
    levels = [0.0371, 0.1, 0.1731, 0.3, 1.3]
    write_case("damper_equivalent_knee_harmonic",
               "damper %s --velocity %s --json" % (knee_args, ",".join("%g" % v for v in levels)),
               {"kind": "knee", "equivalent": "harmonic", "slope_at_zero": 2250.0,
                "points": damper_points(knee, levels, "harmonic")},
               ["# rtol 1e-9 (default): closed form vs quad of the definition, both ~1e-13"],
               "c_eq = 1/(pi V) int F(V sin th) sin th dth by quad between the kinks")
    write_case("damper_equivalent_knee_gaussian",
               "damper %s --equivalent gaussian --velocity %s --json" % (knee_args, ",".join("%g" % v for v in levels)),
               {"kind": "knee", "equivalent": "gaussian", "points": damper_points(knee, levels, "gaussian")},
               ["# rtol 1e-9 (default): erf closed form vs quad of E[F(v) v]/sigma^2 over +-15 sigma"],
               "c_eq = E[F(v) v] / sigma^2 by quad between the kinks")
    table = table_points(os.path.join(DATA, "digressive_dyno.csv"))
    tl = [0.0213, 0.0613, 0.2, 0.7, 2.9]
    for kind in ("harmonic", "gaussian"):
        write_case("damper_equivalent_table_%s" % kind,
                   "damper --damper-table @CASES@/data/digressive_dyno.csv --equivalent %s --velocity %s --json"
                   % (kind, ",".join("%g" % v for v in tl)),
                   {"kind": "table", "equivalent": kind, "points": damper_points(table, tl, kind)},
                   ["# rtol 1e-9 (default): closed form vs quad, both ~1e-13 (table slopes are quotients)"],
                   "data/digressive_dyno.csv, definition by quad between the points")
    # Asymmetric: half of each cycle on each slope, whatever the level.
    write_case("damper_equivalent_asymmetric",
               "damper --rebound 2536.34 --compression 1690.9 --velocity 0.01,0.5,7 --json",
               {"kind": "asymmetric", "points": [{"velocity": v, "c_eq": 0.5 * (2536.34 + 1690.9),
                                                  "force_rebound": 2536.34 * v, "force_compression": -1690.9 * v}
                                                 for v in (0.01, 0.5, 7.0)]},
               ["# rtol 1e-12: c_eq of an asymmetric curve is the mean of the slopes, exact to rounding",
                "rtol 1e-12"], "closed form (c_r + c_c)/2")

    # modes of the car with c_eq: roots of eq. 3.6.
    for kind, lev in (("harmonic", 0.3), ("gaussian", 0.2)):
        c = c_harmonic(knee, lev) if kind == "harmonic" else c_gaussian(lev, knee)
        D, _, _ = cg.quarter2_polys(cg.MS, cg.MU, cg.KS, cg.KT, cg.CT, c)
        body, hop = cg.pole_pairs(D)
        D0, _, _ = cg.quarter2_polys(cg.MS, cg.MU, cg.KS, cg.KT, cg.CT, 2250.0)
        b0, h0 = cg.pole_pairs(D0)
        mb, mh = cg.mode_json("body", body), cg.mode_json("wheel_hop", hop)
        mb["zeta_at_zero"] = -b0.real / abs(b0)
        mh["zeta_at_zero"] = -h0.real / abs(h0)
        write_case("modes_equivalent_%s_knee" % kind,
                   "modes %s --equivalent %s:%g --json" % (knee_args, kind, lev),
                   {"model": "quarter2", "linearised": False, "damping": [c],
                    "equivalent": {"kind": kind, "level": lev, "c_eq": [c]}, "modes": [mb, mh]},
                   ["# rtol 1e-9 (default): c_eq by quad (~1e-13) through the quartic's roots"],
                   "eq. 3.6 with c_s = c_eq(%g m/s) by quad; zeta_at_zero with c_s = 2250" % lev)
    # quarter1 closed form: omega_n = sqrt(k/m), zeta = c_eq / (2 sqrt(k m)).
    ms1, ks1 = 512.7, 19350.0
    c = c_harmonic(knee, 0.17)
    write_case("modes_equivalent_quarter1_closed_form",
               "modes --model quarter1 --ms 512.7 --ks 19350 %s --equivalent harmonic:0.17 --json" % knee_args,
               {"equivalent": {"c_eq": [c]},
                "modes": [{"label": "body", "omega_n": math.sqrt(ks1 / ms1), "f_n": math.sqrt(ks1 / ms1) / (2 * math.pi),
                           "zeta": c / (2 * math.sqrt(ks1 * ms1))}]},
               None, "omega_n = sqrt(k/m), zeta = c_eq / (2 sqrt(k m)), c_eq by quad")

    # frf --quasi-linear on the quarter car, both road laws.
    freqs = [0.7, 1.1, 2.9, 9.7, 13.1]
    for law, amp in (("velocity", 0.3), ("amplitude", 0.013)):
        xs_l, xu_l, V_l, c_l = [], [], [], []
        for f in freqs:
            Y = amp / (2 * math.pi * f) if law == "velocity" else amp
            V, c = ql_point(knee, f, Y)
            xs, xu = q2_response(c, f)
            xs_l.append(xs)
            xu_l.append(xu)
            V_l.append(V)
            c_l.append(c)
        s = [2j * math.pi * f for f in freqs]
        write_case("frf_quasilinear_knee_%s" % law,
                   "frf %s --quasi-linear --%s %g --freq %s --json" % (knee_args, law, amp,
                                                                     ",".join("%g" % f for f in freqs)),
                   {"model": "quarter2", "linearised": False, "frequency_hz": freqs,
                    "quasi_linear": {"law": law, law: amp},
                    "transmissibility": cg.mag_phase(xs_l),
                    "body_acceleration": cg.mag_phase([x * x * v for x, v in zip(s, xs_l)]),
                    "travel": cg.mag_phase([a - b for a, b in zip(xs_l, xu_l)]),
                    "wheel": cg.mag_phase(xu_l),
                    "damper_velocity_amplitude": V_l, "c_eq": c_l},
                   ["# rtol 1e-8: V by 70 bisections (~1e-21 of the bracket) on quad c_eq (~1e-13); the root's",
                    "# sensitivity to c_eq and the transfer-function evaluation leave ~1e-11",
                    "rtol 1e-8"],
                   "V = w Y |x_s - x_u| at c = c_eq(V) by scan + bisection; transfer functions of eq. 3.6")


if __name__ == "__main__":
    main()
