#!/usr/bin/env python3
# cli_golden.py: writes the expected values of the golden CLI cases for `dampspec modes`, `frf` and
# `simulate` (tests/cli/cases/*.expected.json), computed independently of libdampspec in plain Python.
# Run: python3 tests/ref/gen/cli_golden.py   (not run by CI; re-run after changing a case)
# SPDX-License-Identifier: MIT
"""Methods (no numpy): characteristic polynomials (thesis eq. 3.6 for the 2-DoF car) solved by
Durand-Kerner iteration polished by Newton; frequency response from the transfer-function polynomials;
linear step responses from the partial-fraction (residue) sum of X(s) = Y(s) N(s)/D(s); the non-linear
step by classical RK4 with every damper-curve breakpoint crossing located by bisection; MATLAB stepinfo
definitions (DESIGN 4) applied to the exact samples t_i = i / rate. Each case's "_provenance" key names
this script, the Python version and the method."""
import cmath
import json
import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
CASES = os.path.normpath(os.path.join(HERE, "..", "..", "cli", "cases"))
TOOL = "tests/ref/gen/cli_golden.py (Python %d.%d, plain complex arithmetic)" % sys.version_info[:2]

# Thesis Table 3.2 (quarter car) and Table A.1 (half car; c_t = 0, k_R = 0 there).
MS, MU, KS, KT, CT, CS = 439.38, 42.27, 22589.2, 200000.0, 352.27, 2113.62
M_HALF, IX, B = 878.76, 820.0, 0.7


# ---- polynomials (coefficients highest power first) ----------------------------------------------
def padd(a, b):
    n = max(len(a), len(b))
    a = [0.0] * (n - len(a)) + list(a)
    b = [0.0] * (n - len(b)) + list(b)
    return [x + y for x, y in zip(a, b)]


def pmul(a, b):
    out = [0.0] * (len(a) + len(b) - 1)
    for i, x in enumerate(a):
        for j, y in enumerate(b):
            out[i + j] += x * y
    return out


def peval(c, s):
    r = 0j
    for x in c:
        r = r * s + x
    return r


def pder(c):
    n = len(c) - 1
    return [c[i] * (n - i) for i in range(n)]


def roots(c):
    """All roots of the polynomial c: Durand-Kerner (Weierstrass) on the monic form, then Newton."""
    lead = c[0]
    m = [x / lead for x in c]
    n = len(m) - 1
    radius = 1.0 + max(abs(x) for x in m[1:])
    z = [radius * (0.4 + 0.9j) ** k for k in range(n)]
    for _ in range(2000):
        delta = 0.0
        for i in range(n):
            den = 1.0 + 0j
            for j in range(n):
                if j != i:
                    den *= z[i] - z[j]
            step = peval(m, z[i]) / den
            z[i] -= step
            delta = max(delta, abs(step) / max(abs(z[i]), 1e-300))
        if delta < 1e-15:
            break
    d = pder(m)
    for i in range(n):
        for _ in range(5):
            dz = peval(m, z[i]) / peval(d, z[i])
            z[i] -= dz
    return z


# ---- 2-DoF quarter car (thesis eqs. 2.2-2.3, characteristic polynomial eq. 3.6) ---------------------
def quarter2_polys(ms, mu, ks, kt, ct, cs):
    """D(s) and the numerators of x_s/y and x_u/y."""
    P = [cs, ks]  # suspension c_s s + k_s
    Q = [ct, kt]  # tyre c_t s + k_t
    D = [ms * mu, (ms + mu) * cs + ms * ct, (ms + mu) * ks + ms * kt + cs * ct, cs * kt + ct * ks, ks * kt]
    # Cross-check the closed form above against det [[ms s^2 + P, -P], [-P, mu s^2 + P + Q]].
    det = padd(pmul(padd([ms, 0, 0], P), padd([mu, 0, 0], padd(P, Q))), [-x for x in pmul(P, P)])
    assert all(abs(a - b) <= 1e-12 * max(abs(a), 1) for a, b in zip(D, det[-5:])), (D, det)
    Ns = pmul(P, Q)
    Nu = pmul(padd([ms, 0, 0], P), Q)
    return D, Ns, Nu


def pole_pairs(D):
    """Upper-half-plane poles sorted by |p| (all poles of these cars are complex here)."""
    z = [p for p in roots(D) if p.imag > 0]
    assert len(z) * 2 == len(D) - 1, "a real pole: the labelling below assumes complex pairs"
    return sorted(z, key=abs)


def mode_json(label, p):
    w = abs(p)
    return {"label": label, "omega_n": w, "f_n": w / (2 * math.pi), "zeta": -p.real / w,
            "pole": {"re": p.real, "im": p.imag}}


def mag_phase(values):
    mags = [abs(v) for v in values]
    ph = [math.degrees(math.atan2(v.imag, v.real)) for v in values]
    for p in ph:
        # 1e-9 relative noise moves a phase by ~2e-7 deg: one this close to the +-180 cut could flip sign.
        assert abs(abs(p) - 180.0) > 1e-5, "phase at the +-180 cut: choose other frequencies"
    return {"mag": mags, "phase_deg": ph}


# ---- MATLAB stepinfo on samples (DESIGN 4) ----------------------------------------------------------
def stepinfo(t, y, final):
    s = 1.0 if final > 0 else -1.0
    F = abs(final)
    z = [s * v for v in y]
    ip = max(range(len(y)), key=lambda i: (abs(y[i]), -i))
    r = {"final": final, "peak": y[ip], "peak_time": t[ip],
         "overshoot_pct": 100.0 * max(0.0, max(z) - F) / F,
         "undershoot_pct": 100.0 * max(0.0, z[0] - min(z)) / F}

    def cross(i0, level):
        return t[i0] + (level - z[i0]) * (t[i0 + 1] - t[i0]) / (z[i0 + 1] - z[i0])

    # Rise: first sample at or above 90 %, and the last sample below 10 % before it.
    hi, lo = 0.9 * F, 0.1 * F
    ih = next(i for i in range(len(z)) if z[i] >= hi)
    t_hi = t[0] if ih == 0 else cross(ih - 1, hi)
    il = next((i for i in range(ih - 1, -1, -1) if z[i] < lo), None)
    t_lo = t[0] if il is None else cross(il, lo)
    r["rise_time"] = t_hi - t_lo
    # Settling: last sample outside +-2 %, exit interpolated on the band edge it crosses.
    band = 0.02 * F
    io = max(i for i in range(len(z)) if abs(z[i] - F) > band)
    assert io < len(z) - 1, "not settled inside the record"
    edge = F + band if z[io] > F else F - band
    r["settling_time"] = cross(io, edge)
    r["settled"] = True
    return r


def peak_signed(t, x):
    i = max(range(len(x)), key=lambda k: (abs(x[k]), -k))
    return x[i], t[i]


def rms(x):
    return math.sqrt(sum(v * v for v in x) / len(x))


def body_metrics(t, x, final, acc, jerk):
    m = stepinfo(t, x, final)
    pa, pat = peak_signed(t, acc)
    m["peak_acceleration"] = pa
    m["peak_acceleration_time"] = pat
    m["peak_jerk"] = peak_signed(t, jerk)[0] if jerk is not None else None
    m["rms_acceleration"] = rms(acc)
    return m


def residue_series(D, N, A, t, power):
    """A * sum_i N(p_i) p_i^(power-1) / D'(p_i) e^{p_i t}: the (power)th derivative of the step response
    for t > 0 (power 0 adds the static value N(0)/D(0))."""
    dD = pder(D)
    ps = roots(D)
    res = [peval(N, p) / peval(dD, p) for p in ps]
    out = []
    for tt in t:
        v = sum(r * p ** (power - 1) * cmath.exp(p * tt) for r, p in zip(res, ps))
        if power == 0:
            v += N[-1] / D[-1]
        out.append(A * v.real)
    return out


# ---- linear quarter car on a sweep: exact modal convolution --------------------------------------
def gauss_legendre(n):
    """Nodes and weights on [0, 1] (Newton on the Legendre polynomial P_n)."""
    nodes, weights = [], []
    for k in range(1, n + 1):
        x = math.cos(math.pi * (k - 0.25) / (n + 0.5))
        for _ in range(100):
            p0, p1 = 1.0, x
            for m in range(2, n + 1):
                p0, p1 = p1, ((2 * m - 1) * x * p1 - (m - 1) * p0) / m
            dp = n * (x * p1 - p0) / (x * x - 1)
            dx = p1 / dp
            x -= dx
            if abs(dx) < 1e-16:
                break
        nodes.append(0.5 * (1 - x))
        weights.append(1.0 / ((1 - x * x) * dp * dp))
    return nodes, weights


def sweep_height(t, f0, f1, T, law, amplitude=None, velocity=None):
    """DESIGN 1: y = A(f(t)) sin(phi(t)), phi = 2 pi int_0^t f; zero from T on."""
    if t < 0 or t >= T:
        return 0.0
    if law == "log":
        r = f1 / f0
        f = f0 * r ** (t / T)
        phi = 2 * math.pi * f0 * T * (r ** (t / T) - 1) / math.log(r)
    else:
        f = f0 + (f1 - f0) * t / T
        phi = 2 * math.pi * (f0 * t + 0.5 * (f1 - f0) * t * t / T)
    a = amplitude if velocity is None else velocity / (2 * math.pi * f)
    return a * math.sin(phi)


def convolve_samples(D, N, y, n, rate, gl=10):
    """x(t_i) = sum_k r_k int_0^t_i e^{p_k (t_i - tau)} y(tau) dtau on t_i = i / rate, advanced exactly
    from sample to sample with a gl-point Gauss-Legendre rule inside each interval (deg N < deg D)."""
    dD = pder(D)
    ps = roots(D)
    res = [peval(N, p) / peval(dD, p) for p in ps]
    h = 1.0 / rate
    nodes, weights = gauss_legendre(gl)
    g = [0j] * len(ps)
    decay = [cmath.exp(p * h) for p in ps]
    kern = [[cmath.exp(p * h * (1 - u)) * w * h for u, w in zip(nodes, weights)] for p in ps]
    out = [0.0]
    for i in range(1, n):
        t0 = (i - 1) * h
        yv = [y(t0 + u * h) for u in nodes]
        for k in range(len(ps)):
            g[k] = decay[k] * g[k] + sum(c * v for c, v in zip(kern[k], yv))
        out.append(sum(r * gk for r, gk in zip(res, g)).real)
    return out


def summary(x):
    return {"min": min(x), "max": max(x), "rms": rms(x)}


# ---- non-linear quarter car: RK4 with breakpoint crossings located ----------------------------------
class Knee:
    """Piecewise-linear per direction: F = ls v up to the knee, continuous, hs beyond (compression mirrored)."""

    def __init__(self, rb, cp):
        self.rb, self.cp = rb, cp

    def force(self, v):
        ls, hs, kn = self.rb if v >= 0 else self.cp
        a = abs(v)
        f = ls * a if a <= kn else ls * kn + hs * (a - kn)
        return f if v >= 0 else -f

    def slope(self, v):
        ls, hs, kn = self.rb if v >= 0 else self.cp
        return ls if abs(v) < kn else hs

    def piece(self, v):
        if v >= 0:
            return 1 if v < self.rb[2] else 2
        return -1 if -v < self.cp[2] else -2

    def line(self, k, v):
        """Force of piece k's straight line at v (extended past the piece's ends)."""
        if k == 1:
            return self.rb[0] * v
        if k == 2:
            return self.rb[0] * self.rb[2] + self.rb[1] * (v - self.rb[2])
        if k == -1:
            return self.cp[0] * v
        return -self.cp[0] * self.cp[2] + self.cp[1] * (v + self.cp[2])


def q2_rhs(state, y, damper, piece):
    """2-DoF car with the damper held on one piece's line, so one RK4 step integrates a smooth system."""
    xs, xu, vs, vu = state
    f = damper.line(piece, vs - vu)
    a_s = -(KS * (xs - xu) + f) / MS
    a_u = (KS * (xs - xu) + f - CT * vu - KT * (xu - y)) / MU
    return [vs, vu, a_s, a_u]


def rk4(state, h, y, damper, piece):
    def add(a, b, c):
        return [x + c * z for x, z in zip(a, b)]

    k1 = q2_rhs(state, y, damper, piece)
    k2 = q2_rhs(add(state, k1, h / 2), y, damper, piece)
    k3 = q2_rhs(add(state, k2, h / 2), y, damper, piece)
    k4 = q2_rhs(add(state, k3, h), y, damper, piece)
    return [s + h / 6 * (a + 2 * b + 2 * c + d) for s, a, b, c, d in zip(state, k1, k2, k3, k4)]


def knee_step_run(damper, A, duration, rate, sub):
    """Channels of the 2-DoF car with a knee curve on an ideal step A (tyre-damping impulse gives the
    wheel xdot_u(0+) = c_t A / m_u), RK4 with `sub` steps per sample, crossings bisected to 1e-15 s."""
    state = [0.0, 0.0, 0.0, CT * A / MU]
    h = 1.0 / rate / sub
    n = int(round(duration * rate)) + 1
    out = {"t": [], "xs": [], "xu": [], "as": [], "au": [], "js": [], "travel": [], "v": [], "f": []}

    def record(ti, st):
        xs, xu, vs, vu = st
        v = vs - vu
        f = damper.force(v)
        a_s = -(KS * (xs - xu) + f) / MS
        a_u = (KS * (xs - xu) + f - CT * vu - KT * (xu - A)) / MU
        js = -(KS * (vs - vu) + damper.slope(v) * (a_s - a_u)) / MS
        for k, val in zip(out.keys(), [ti, xs, xu, a_s, a_u, js, xs - xu, v, f]):
            out[k].append(val)

    record(0.0, state)

    def vel(st):
        return st[2] - st[3]

    for i in range(1, n):
        for _ in range(sub):
            rest = h
            while rest > 0:
                piece = damper.piece(vel(state))
                trial = rk4(state, rest, A, damper, piece)
                if damper.piece(vel(trial)) == piece:
                    state = trial
                    break
                # The damper leaves its piece inside this step: bisect for the crossing instant, step to just
                # past it on the old piece's line (continuous force), and go on from there.
                lo, hi = 0.0, rest
                while hi - lo > 1e-15:
                    mid = 0.5 * (lo + hi)
                    if damper.piece(vel(rk4(state, mid, A, damper, piece))) == piece:
                        lo = mid
                    else:
                        hi = mid
                state = rk4(state, hi, A, damper, piece)
                rest -= hi
        record(i / rate, state)
    return out


def sweep_jet(t, f0, f1, T, amp, active=None):
    """Height and rate of the log sweep with constant displacement amplitude (zero from T on). active
    overrides the t < T test, so a step that ends at T sees the sweep's left-hand limit there."""
    if active is None:
        active = 0 <= t < T
    if not active:
        return 0.0, 0.0
    r = f1 / f0
    f = f0 * r ** (t / T)
    phi = 2 * math.pi * f0 * T * (r ** (t / T) - 1) / math.log(r)
    return amp * math.sin(phi), amp * 2 * math.pi * f * math.cos(phi)


def knee_sweep_run(damper, f0, f1, T, amp, duration, rate, sub):
    """Channels of the 2-DoF car with a knee curve on a log sweep, RK4 with `sub` steps per sample and the
    road evaluated in closed form at every stage; breakpoint crossings bisected to 1e-15 s; the height
    jump at T (sweep end) gives the wheel the tyre-damping impulse c_t dy / m_u."""
    def rhs(st, t, piece, active):
        xs, xu, vs, vu = st
        y, yd = sweep_jet(t, f0, f1, T, amp, active)
        f = damper.line(piece, vs - vu)
        return [vs, vu, -(KS * (xs - xu) + f) / MS, (KS * (xs - xu) + f + CT * (yd - vu) + KT * (y - xu)) / MU]

    def step(st, t, h, piece):
        def add(a, b, c):
            return [x + c * z for x, z in zip(a, b)]
        # Steps never straddle T (a sample instant): one that starts before it sees the sweep throughout.
        active = t < T - 0.5 * h
        k1 = rhs(st, t, piece, active)
        k2 = rhs(add(st, k1, h / 2), t + h / 2, piece, active)
        k3 = rhs(add(st, k2, h / 2), t + h / 2, piece, active)
        k4 = rhs(add(st, k3, h), t + h, piece, active)
        return [x + h / 6 * (a + 2 * b + 2 * c + d) for x, a, b, c, d in zip(st, k1, k2, k3, k4)]

    def vel(st):
        return st[2] - st[3]

    state = [0.0, 0.0, 0.0, 0.0]
    h = 1.0 / rate / sub
    n = int(round(duration * rate)) + 1
    i_end = int(round(T * rate))
    xs_out, xu_out, v_out = [0.0], [0.0], [0.0]
    for i in range(1, n):
        for j in range(sub):
            t = (i - 1) / rate + j * h
            rest = h
            while rest > 0:
                piece = damper.piece(vel(state))
                trial = step(state, t, rest, piece)
                if damper.piece(vel(trial)) == piece:
                    state = trial
                    break
                lo, hi = 0.0, rest
                while hi - lo > 1e-15:
                    mid = 0.5 * (lo + hi)
                    if damper.piece(vel(step(state, t, mid, piece))) == piece:
                        lo = mid
                    else:
                        hi = mid
                state = step(state, t, hi, piece)
                t += hi
                rest -= hi
        if i == i_end:
            y_left = sweep_jet(T, f0, f1, T, amp, True)[0]
            state[3] += CT * (0.0 - y_left) / MU
        xs_out.append(state[0])
        xu_out.append(state[1])
        v_out.append(vel(state))
    return xs_out, xu_out, v_out


# ---- cases ------------------------------------------------------------------------------------------
def write_case(name, args, expected, tol_lines=None, note=""):
    expected = dict(expected)
    expected["_provenance"] = TOOL + (": " + note if note else "")
    with open(os.path.join(CASES, name + ".args"), "w") as f:
        f.write(args + "\n")
    with open(os.path.join(CASES, name + ".expected.json"), "w") as f:
        json.dump(expected, f, indent=1)
        f.write("\n")
    if tol_lines:
        with open(os.path.join(CASES, name + ".tol"), "w") as f:
            f.write("\n".join(tol_lines) + "\n")
    print("wrote", name)


def main():
    os.makedirs(CASES, exist_ok=True)

    # modes, quarter2 reference car: roots of eq. 3.6.
    D, Ns, Nu = quarter2_polys(MS, MU, KS, KT, CT, CS)
    body, hop = pole_pairs(D)
    write_case("modes_quarter2_reference", "modes --json",
               {"model": "quarter2", "linearised": False,
                "modes": [mode_json("body", body), mode_json("wheel_hop", hop)]},
               ["# rtol 1e-9 (default): eigenvalues of the state matrix vs roots of eq. 3.6, both near 1e-15"],
               "roots of thesis eq. 3.6 by Durand-Kerner + Newton")

    # modes with a straight-line dyno table F = c_s v: the same car as the reference.
    write_case("modes_quarter2_damper_table", "modes --damper-table @CASES@/data/linear_dyno.csv --json",
               {"model": "quarter2", "modes": [mode_json("body", body), mode_json("wheel_hop", hop)]},
               ["# rtol 1e-9 (default): the table's slopes are quotients of the points, exact to ~1e-16"],
               "table points on F = 2113.62 v (data/linear_dyno.csv); roots of eq. 3.6")

    # modes, quarter2 with the asymmetric knee curve: linearised at v = 0, where rebound and
    # compression LS slopes meet, as their mean (damper.h ds_damper_linearised).
    c_lin = 0.5 * (2800.0 + 1400.0)
    D2, _, _ = quarter2_polys(MS, MU, KS, KT, CT, c_lin)
    b2, h2 = pole_pairs(D2)
    write_case("modes_quarter2_knee_linearised",
               "modes --rebound 2800,1100,0.12 --compression 1400,650,0.08 --json",
               {"model": "quarter2", "linearised": True, "damping": [c_lin],
                "modes": [mode_json("body", b2), mode_json("wheel_hop", h2)]},
               None, "eq. 3.6 with c_s = (2800 + 1400)/2 N s/m")

    # modes, quarter1: closed form omega_n = sqrt(k/m), zeta = c / (2 sqrt(k m)).
    ms1, ks1, cs1 = 512.7, 19350.0, 1733.0
    wn = math.sqrt(ks1 / ms1)
    ze = cs1 / (2 * math.sqrt(ks1 * ms1))
    write_case("modes_quarter1_closed_form", "modes --model quarter1 --ms 512.7 --ks 19350 --cs 1733 --json",
               {"model": "quarter1", "linearised": False,
                "modes": [{"label": "body", "omega_n": wn, "f_n": wn / (2 * math.pi), "zeta": ze,
                           "pole": {"re": -ze * wn, "im": wn * math.sqrt(1 - ze * ze)}}]},
               None, "closed form omega_n = sqrt(k/m), zeta = c/(2 sqrt(k m))")

    # The same car with the flags in another order (--model last) and in --name=value form.
    write_case("modes_quarter1_flags_any_order", "modes --ks=19350 --cs 1733 --ms=512.7 --model=quarter1 --json",
               {"model": "quarter1",
                "modes": [{"label": "body", "omega_n": wn, "f_n": wn / (2 * math.pi), "zeta": ze}]},
               None, "closed form omega_n = sqrt(k/m), zeta = c/(2 sqrt(k m)); flags parsed in any order")

    # modes, half-roll reference (b_1 = b_2, m_1 = m_2, k_R = 0): bounce and roll decouple into two
    # 2-DoF cars, bounce with m_s = m/2, roll with m_s = I_x / (2 b^2) (z = b phi), both with c_t = 0.
    Db, _, _ = quarter2_polys(M_HALF / 2, MU, KS, KT, 0.0, CS)
    Dr, Nsr, _ = quarter2_polys(IX / (2 * B * B), MU, KS, KT, 0.0, CS)
    bb, bh = pole_pairs(Db)
    rb, rh = pole_pairs(Dr)
    modes = sorted([mode_json("bounce", bb), mode_json("hop", bh), mode_json("roll", rb), mode_json("tramp", rh)],
                   key=lambda m: m["omega_n"])
    write_case("modes_half_roll_reference", "modes --model half-roll --json",
               {"model": "half-roll", "linearised": False, "modes": modes},
               None, "symmetric half car = bounce car (m/2) + roll car (I_x/(2 b^2)), eq. 3.6 each")

    # frf, quarter2 reference: transfer-function polynomials at s = i 2 pi f.
    freqs = [0.5, 1.13, 3.7, 11.4, 17.9]
    s = [2j * math.pi * f for f in freqs]
    Xs = [peval(Ns, x) / peval(D, x) for x in s]
    Xu = [peval(Nu, x) / peval(D, x) for x in s]
    write_case("frf_quarter2_reference", "frf --freq 0.5,1.13,3.7,11.4,17.9 --json",
               {"model": "quarter2", "linearised": False, "frequency_hz": freqs,
                "transmissibility": mag_phase(Xs),
                "body_acceleration": mag_phase([x * x * v for x, v in zip(s, Xs)]),
                "tyre_force": mag_phase([(KT + CT * x) * (1 - u) for x, u in zip(s, Xu)]),
                "travel": mag_phase([a - b for a, b in zip(Xs, Xu)]),
                "wheel": mag_phase(Xu),
                "wheel_acceleration": mag_phase([x * x * u for x, u in zip(s, Xu)])},
               None, "x_s/y = (c_s s + k_s)(c_t s + k_t)/D(s), x_u/y = (m_s s^2 + c_s s + k_s)(c_t s + k_t)/D(s)")

    # frf on the default log grid form: f_i = fmin (fmax/fmin)^(i/(n-1)), both ends included.
    grid = [0.1 * (200.0 ** (i / 6.0)) for i in range(7)]
    grid[-1] = 20.0
    sg = [2j * math.pi * f for f in grid]
    write_case("frf_quarter2_log_grid", "frf --fmin 0.1 --fmax 20 --points 7 --json",
               {"model": "quarter2", "frequency_hz": grid,
                "transmissibility": mag_phase([peval(Ns, x) / peval(D, x) for x in sg])},
               ["# the grid may be built by exp/log or pow: a few ulps apart, and |H| follows within a few more",
                "rtol 1e-13",
                "# at 0.1 Hz the phase is -0.026 deg: its imaginary part is a small difference in the solve,",
                "# relative error ~1e-13 there (measured 7.7e-14)",
                "at transmissibility.phase_deg rtol 1e-11"],
               "log grid by pow; x_s/y from eq. 3.6's transfer function")

    # frf, quarter1: (c s + k)/(m s^2 + c s + k); travel x - y.
    freqs1 = [0.31, 1.0, 1.09, 4.2]
    s1 = [2j * math.pi * f for f in freqs1]
    T1 = [(cs1 * x + ks1) / (ms1 * x * x + cs1 * x + ks1) for x in s1]
    write_case("frf_quarter1_closed_form", "frf --model quarter1 --ms 512.7 --ks 19350 --cs 1733 "
               "--freq 0.31,1,1.09,4.2 --json",
               {"model": "quarter1", "frequency_hz": freqs1, "transmissibility": mag_phase(T1),
                "body_acceleration": mag_phase([x * x * v for x, v in zip(s1, T1)]),
                "travel": mag_phase([v - 1 for v in T1])},
               None, "T(s) = (c s + k)/(m s^2 + c s + k) (thesis eq. 2.17 with the damper's zero)")

    # frf, half-roll in anti-phase: pure roll; phi/y = T_roll / b with the roll car's transmissibility.
    freqsr = [0.6, 0.83, 2.5, 10.7]
    sr = [2j * math.pi * f for f in freqsr]
    Tr = [peval(Nsr, x) / peval(Dr, x) / B for x in sr]
    write_case("frf_half_roll_anti_phase", "frf --model half-roll --phase anti --freq 0.6,0.83,2.5,10.7 --json",
               {"model": "half-roll", "frequency_hz": freqsr, "roll": mag_phase(Tr),
                "transmissibility": {"mag": [0.0] * len(freqsr)}},
               ["# bounce is exactly unexcited in anti-phase; rounding of the complex solve leaves ~1e-16 m/m",
                "at transmissibility.mag atol 1e-12"],
               "anti-phase road drives only the roll car (I_x/(2 b^2)); phi = z / b")

    # simulate, quarter2 linear step: residues of A N(s)/(s D(s)), sampled at 1 kHz.
    A, dur, rate = 0.05, 5.0, 1000.0
    t = [i / rate for i in range(int(dur * rate) + 1)]
    xs = residue_series(D, Ns, A, t, 0)
    xu = residue_series(D, Nu, A, t, 0)
    vs = residue_series(D, Ns, A, t, 1)
    vu = residue_series(D, Nu, A, t, 1)
    a_s = residue_series(D, Ns, A, t, 2)
    a_u = residue_series(D, Nu, A, t, 2)
    j_s = residue_series(D, Ns, A, t, 3)
    travel = [a - b for a, b in zip(xs, xu)]
    vel = [a - b for a, b in zip(vs, vu)]
    write_case("simulate_quarter2_step_linear", "simulate --step 0.05 --duration 5 --rate 1000 --json",
               {"model": "quarter2",
                "metrics": {"body": body_metrics(t, xs, A, a_s, j_s), "wheel": body_metrics(t, xu, A, a_u, None),
                            "travel": {"min": min(travel), "max": max(travel)},
                            "damper_velocity": {"min": min(vel), "max": max(vel)},
                            "damper_force": {"min": CS * min(vel), "max": CS * max(vel)}}},
               ["# rtol 1e-9 (default): the exact integrator vs the residue sum, both at rounding level",
                "# times are sample instants or interpolated crossings; a 1e-9 relative error in y moves an",
                "# interpolated crossing by about 1e-9 of a sample: covered by the default"],
               "step response = residues of A N(s)/(s D(s)); stepinfo definitions on t_i = i/1000 s")

    # simulate, quarter2 ramped step y = A t / T_r (t < T_r), then A: x = A/T_r [R(t) - R(t - T_r)] with R the
    # integral of the unit step response, R(t) = t + sum_i c_i (e^{p_i t} - 1)/p_i, c_i = N(p_i)/(p_i D'(p_i));
    # derivatives from the residue sums (right-hand limits at the ramp's corner).
    t_r = 0.1
    dDq = pder(D)
    pq = roots(D)

    def ramp_disp(Nq, tt):
        if tt <= 0:
            return 0.0
        v = tt * Nq[-1] / D[-1]
        for p_ in pq:
            v += peval(Nq, p_) / (p_ * peval(dDq, p_)) * (cmath.exp(p_ * tt) - 1) / p_
        return v.real

    def ramp_series(Nq, power):
        out = []
        now = residue_series(D, Nq, 1.0, t, power - 1) if power > 0 else None
        later = residue_series(D, Nq, 1.0, [max(x - t_r, 0.0) for x in t], power - 1) if power > 0 else None
        for i, tt in enumerate(t):
            if power == 0:
                out.append(A / t_r * (ramp_disp(Nq, tt) - ramp_disp(Nq, tt - t_r)))
            else:
                out.append(A / t_r * (now[i] - (later[i] if tt >= t_r else 0.0)))
        return out

    xs_r, xu_r = ramp_series(Ns, 0), ramp_series(Nu, 0)
    vs_r, vu_r = ramp_series(Ns, 1), ramp_series(Nu, 1)
    as_r, au_r, js_r = ramp_series(Ns, 2), ramp_series(Nu, 2), ramp_series(Ns, 3)
    tr_r = [a - b for a, b in zip(xs_r, xu_r)]
    vl_r = [a - b for a, b in zip(vs_r, vu_r)]
    write_case("simulate_quarter2_ramped_step", "simulate --step 0.05 --ramp 0.1 --duration 5 --json",
               {"model": "quarter2", "input": {"kind": "step", "amplitude": A, "ramp": t_r},
                "metrics": {"body": body_metrics(t, xs_r, A, as_r, js_r), "wheel": body_metrics(t, xu_r, A, au_r, None),
                            "travel": {"min": min(tr_r), "max": max(tr_r)},
                            "damper_velocity": {"min": min(vl_r), "max": max(vl_r)},
                            "damper_force": {"min": CS * min(vl_r), "max": CS * max(vl_r)}}},
               ["# rtol 1e-9 (default): exact integrator vs the ramp's closed form (integrated residue sums)"],
               "ramp = (step response integrated)/T_r superposed at 0 and T_r")

    # simulate, quarter1 linear step at 100 kHz: the continuous closed form of the true model
    # x(t) = A [1 - e^{-sigma t} (cos w_d t - (sigma / w_d) sin w_d t)] peaks at w_d t_p = pi - atan2(2 sigma w_d,
    # w_d^2 - sigma^2); the sampled peak differs by about (w_n h)^2 / 8 relative.
    sig, wd = ze * wn, wn * math.sqrt(1 - ze * ze)
    tp = (math.pi - math.atan2(2 * sig * wd, wd * wd - sig * sig)) / wd
    peak = A * (1 - math.exp(-sig * tp) * (math.cos(wd * tp) - sig / wd * math.sin(wd * tp)))
    h = 1e-5
    write_case("simulate_quarter1_step_closed_form",
               "simulate --model quarter1 --ms 512.7 --ks 19350 --cs 1733 --step 0.05 --duration 3 --rate 100000 --json",
               {"model": "quarter1",
                "metrics": {"body": {"final": A, "peak": peak, "peak_time": tp,
                                     "overshoot_pct": 100 * (peak - A) / A}}},
               ["# the record is sampled every h = 1e-5 s: the largest sample misses the continuous peak by at",
                "# most x''(t_p) (h/2)^2 / 2, i.e. (w_n h)^2 / 8 = %.1e of A, and its time by h/2" % ((wn * h) ** 2 / 8),
                "at metrics.body.peak rtol 1e-9",
                "# overshoot = 100 (peak - A)/A: the same miss relative to peak - A = 0.48 A is 1e-9",
                "at metrics.body.overshoot_pct rtol 1e-8",
                "at metrics.body.peak_time rtol %.1e" % (0.5 * h / tp * 1.01)],
               "closed-form peak of (c s + k)/(m s^2 + c s + k) for a step")

    # simulate on a log sweep: the recorded road is y = A sin(phi(t)), phi = 2 pi f0 T (r^(t/T) - 1) / ln r,
    # r = f1/f0, and zero from T on (right-hand limit at T); its sampled min, max and RMS.
    f0, f1, T, A0, durs = 0.1, 20.0, 20.0, 0.01, 22.0
    r = f1 / f0
    road = []
    for i in range(int(durs * 1000) + 1):
        ti = i / 1000.0
        road.append(A0 * math.sin(2 * math.pi * f0 * T * (r ** (ti / T) - 1) / math.log(r)) if ti < T else 0.0)
    write_case("simulate_sweep_road_summary",
               "simulate --sweep 0.1:20:20 --amplitude 0.01 --duration 22 --json",
               {"model": "quarter2", "summary": {"road": {"unit": "m", "min": min(road), "max": max(road),
                                                          "rms": rms(road)}}},
               ["# the road is closed-form: sampled values agree to rounding of sin at phases up to 2 pi 75",
                "rtol 1e-9"],
               "closed-form log sweep (DESIGN 1) sampled at 1 kHz, zero for t >= T")

    # simulate, half-roll on an anti-phase sweep: the symmetric car (b_1 = b_2, m_1 = m_2) is driven in
    # pure roll, so bounce stays 0 (a symmetry invariant) and the right road is the left one negated.
    f0, f1, T, A0, durs = 0.5, 5.0, 10.0, 0.02, 10.0
    r = f1 / f0
    left = []
    for i in range(int(durs * 1000) + 1):
        ti = i / 1000.0
        left.append(A0 * math.sin(2 * math.pi * f0 * T * (r ** (ti / T) - 1) / math.log(r)) if ti < T else 0.0)
    write_case("simulate_half_roll_anti_phase_sweep",
               "simulate --model half-roll --sweep 0.5:5:10 --amplitude 0.02 --phase anti --duration 10 --json",
               {"model": "half-roll", "input": {"anti_phase": True},
                "summary": {"left_road": {"min": min(left), "max": max(left), "rms": rms(left)},
                            "right_road": {"min": -max(left), "max": -min(left), "rms": rms(left)},
                            "bounce_displacement": {"min": 0.0, "max": 0.0, "rms": 0.0},
                            "bounce_acceleration": {"min": 0.0, "max": 0.0, "rms": 0.0}}},
               ["# bounce is zero by symmetry; rounding in the transition matrices leaves ~1e-17 m against a",
                "# roll response of ~1e-2 m at the wheels, so 1e-12 (m, m/s^2) is 1e-10 of the signal",
                "at summary.bounce_displacement atol 1e-12",
                "at summary.bounce_acceleration atol 1e-10"],
               "closed-form log sweep on the left wheel, its negative on the right; bounce 0 by symmetry")

    # simulate, quarter2 on sweeps: the linear car's exact response by modal convolution, both amplitude
    # laws and both sweep laws; the sweep ends at T with a jump in height, then the car rings out.
    for name, args, law, amp, vel in [
            ("simulate_quarter2_sweep_log_linear_car", "--sweep 0.1:20:20 --amplitude 0.01", "log", 0.01, None),
            ("simulate_quarter2_sweep_velocity_linear_law", "--sweep 0.5:15:12 --sweep-law linear --velocity 0.05",
             "linear", None, 0.05)]:
        f0s, f1s, Ts = [float(x) for x in args.split()[1].split(":")]
        durs = Ts + 2.0
        nsamp = int(round(durs * 1000)) + 1
        yfun = (lambda tt, f0s=f0s, f1s=f1s, Ts=Ts, law=law, amp=amp, vel=vel:
                sweep_height(tt, f0s, f1s, Ts, law, amp, vel))
        xs_w = convolve_samples(D, Ns, yfun, nsamp, 1000.0)
        xu_w = convolve_samples(D, Nu, yfun, nsamp, 1000.0)
        write_case(name, "simulate %s --duration %g --json" % (args, durs),
                   {"model": "quarter2",
                    "summary": {"body_displacement": summary(xs_w), "wheel_displacement": summary(xu_w),
                                "travel": summary([a - b for a, b in zip(xs_w, xu_w)])}},
                   ["# rtol 1e-9 (default): exact integrator vs modal convolution (10-point Gauss-Legendre per",
                    "# 1 ms interval, quadrature error far below rounding); sweep phases reach 2 pi 100 rad, whose",
                    "# rounding (~1e-13 relative) is the floor of both"],
                   "modal convolution of the closed-form %s sweep with x/y = N(s)/D(s) (eq. 3.6)" % law)

    # simulate, quarter2 with the knee curve on a log sweep: independent RK4 (see knee_sweep_run).
    dmp_s = Knee((2800.0, 1100.0, 0.12), (1400.0, 650.0, 0.08))
    xs_k, xu_k, v_k = knee_sweep_run(dmp_s, 0.5, 15.0, 10.0, 0.01, 11.0, 1000.0, 20)
    write_case("simulate_quarter2_sweep_knee",
               "simulate --rebound 2800,1100,0.12 --compression 1400,650,0.08 --sweep 0.5:15:10 --amplitude 0.01 "
               "--duration 11 --json",
               {"model": "quarter2",
                "summary": {"body_displacement": summary(xs_k), "wheel_displacement": summary(xu_k),
                            "damper_velocity": summary(v_k),
                            "damper_force": {"min": dmp_s.force(min(v_k)), "max": dmp_s.force(max(v_k))}}},
               ["# reference: RK4 at h = 50 us, road in closed form at every stage, crossings bisected; step",
                "# halving showed 4th order (5 -> 20 steps per sample: 1.1e-9, 10 -> 20: 6.4e-11), so the",
                "# reference is within ~5e-12 and 1e-9 is what the exact integrator must meet",
                "rtol 1e-9"],
               "RK4, 20 steps per 1 ms sample, knee/zero crossings bisected, sweep-end impulse applied")

    # simulate, half-pitch step: the front wheel meets the step at 0, the rear one tau = (a1 + a2)/speed
    # later. With a_1 = a_2 = a, m_1 = m_2, k_1 = k_2 the car splits into a bounce car (m_s = m/2, road
    # (y_f + y_r)/2) and a pitch car (m_s = I_y/(2 a^2), coordinate z = a theta, road (y_r - y_f)/2), both
    # with c_t = 0; wheels u_f = s - d, u_r = s + d from the cars' wheel coordinates s and d. Each car's
    # response is its unit step response (residue sum) superposed at 0 and tau (right-hand limit at tau).
    a_pitch, speed, iy = 0.7, 20.0, 820.0
    tau = (a_pitch + a_pitch) / speed
    Dbo, Nbs, Nbu = quarter2_polys(M_HALF / 2, MU, KS, KT, 0.0, CS)
    Dpi, Nps, Npu = quarter2_polys(iy / (2 * a_pitch ** 2), MU, KS, KT, 0.0, CS)
    dur_p = 4.0
    tp_ = [i / 1000.0 for i in range(int(dur_p * 1000) + 1)]

    def delayed(D_, N_, power, sign0, sign1):
        """A/2 (sign0 S(t) + sign1 S(t - tau)) for the power-th derivative of the unit step response S."""
        now = residue_series(D_, N_, 1.0, tp_, power)
        later_t = [t_ - tau for t_ in tp_]
        later = residue_series(D_, N_, 1.0, [max(x, 0.0) for x in later_t], power)
        return [0.5 * A * (sign0 * a_ + (sign1 * b_ if lt >= 0 else 0.0)) for a_, b_, lt in zip(now, later, later_t)]

    xb = delayed(Dbo, Nbs, 0, 1, 1)
    sb = delayed(Dbo, Nbu, 0, 1, 1)
    zp = delayed(Dpi, Nps, 0, -1, 1)
    dp = delayed(Dpi, Npu, 0, -1, 1)
    vb, vsb = delayed(Dbo, Nbs, 1, 1, 1), delayed(Dbo, Nbu, 1, 1, 1)
    vz, vd = delayed(Dpi, Nps, 1, -1, 1), delayed(Dpi, Npu, 1, -1, 1)
    ab, asb = delayed(Dbo, Nbs, 2, 1, 1), delayed(Dbo, Nbu, 2, 1, 1)
    az, ad = delayed(Dpi, Nps, 2, -1, 1), delayed(Dpi, Npu, 2, -1, 1)
    jb = delayed(Dbo, Nbs, 3, 1, 1)
    theta = [z / a_pitch for z in zp]
    uf = [s_ - d_ for s_, d_ in zip(sb, dp)]
    ur = [s_ + d_ for s_, d_ in zip(sb, dp)]
    auf = [s_ - d_ for s_, d_ in zip(asb, ad)]
    aur = [s_ + d_ for s_, d_ in zip(asb, ad)]
    # Mounts: front point x - a theta = x - z, rear x + z (theta nose down), travel = point - wheel.
    tr_f = [x - z - u for x, z, u in zip(xb, zp, uf)]
    tr_r = [x + z - u for x, z, u in zip(xb, zp, ur)]
    v_f = [x - z - (s_ - d_) for x, z, s_, d_ in zip(vb, vz, vsb, vd)]
    v_r = [x + z - (s_ + d_) for x, z, s_, d_ in zip(vb, vz, vsb, vd)]
    pk, pkt = peak_signed(tp_, theta)
    pa, pat = peak_signed(tp_, [z / a_pitch for z in az])

    def mount(tr, v):
        return {"min": min(tr), "max": max(tr)}, {"min": min(v), "max": max(v)}, \
            {"min": CS * min(v), "max": CS * max(v)}

    mf, mr = mount(tr_f, v_f), mount(tr_r, v_r)
    write_case("simulate_half_pitch_step_delay",
               "simulate --model half-pitch --step 0.05 --duration 4 --json",
               {"model": "half-pitch",
                "metrics": {"bounce": body_metrics(tp_, xb, A, ab, jb),
                            "pitch": {"final": 0.0, "peak": pk, "peak_time": pkt, "overshoot_pct": None,
                                      "rise_time": None, "settling_time": None, "peak_acceleration": pa,
                                      "peak_acceleration_time": pat, "rms_acceleration": rms([z / a_pitch for z in az])},
                            "front_wheel": body_metrics(tp_, uf, A, auf, None),
                            "rear_wheel": body_metrics(tp_, ur, A, aur, None),
                            "travel": {"front": mf[0], "rear": mr[0]},
                            "damper_velocity": {"front": mf[1], "rear": mr[1]},
                            "damper_force": {"front": mf[2], "rear": mr[2]}}},
               ["# rtol 1e-9 (default): exact integrator vs the residue sums of the two decoupled cars"],
               "half-pitch = bounce car (m/2) + pitch car (I_y/(2 a^2)); rear step delayed by (a1+a2)/speed = 0.07 s")

    # simulate, quarter2 with the asymmetric knee curve: independent RK4 (40 steps per sample) with
    # bisected crossings. Step halving (10 -> 20 steps per sample) changed the metrics by <= 6.2e-11 and
    # (5 -> 10) by 1.0e-9: fourth order, so at 40 steps the reference is within ~4e-12.
    dmp = Knee((2800.0, 1100.0, 0.12), (1400.0, 650.0, 0.08))
    run = knee_step_run(dmp, A, 3.0, 1000.0, 40)
    tt = run["t"]
    # The same curve as dyno points (the knees and the origin are points; beyond the ends the table
    # extrapolates its end slopes, which are the HS slopes): the run must not change.
    with open(os.path.join(CASES, "data", "knee_dyno.csv"), "w") as f:
        f.write("# points on rebound 2800,1100,0.12 / compression 1400,650,0.08 (tests/ref/gen/cli_golden.py)\n")
        f.write("velocity,force\n")
        for v in [-3.0, -0.08, 0.0, 0.12, 3.0]:
            f.write("%r,%r\n" % (v, dmp.force(v)))
    write_case("simulate_quarter2_step_knee",
               "simulate --rebound 2800,1100,0.12 --compression 1400,650,0.08 --step 0.05 --duration 3 --json",
               {"model": "quarter2",
                "metrics": {"body": body_metrics(tt, run["xs"], A, run["as"], run["js"]),
                            "wheel": body_metrics(tt, run["xu"], A, run["au"], None),
                            "travel": {"min": min(run["travel"]), "max": max(run["travel"])},
                            "damper_velocity": {"min": min(run["v"]), "max": max(run["v"])},
                            "damper_force": {"min": min(run["f"]), "max": max(run["f"])}}},
               ["# reference: RK4 at h = 25 us with crossings bisected to 1e-15 s; step halving shows 4th order",
                "# and puts its error near 4e-12, so 1e-9 is what the exact integrator must meet (DESIGN 6 asks",
                "# 1e-6 of non-linear metrics; we hold the exact one to its real accuracy)",
                "rtol 1e-9"],
               "RK4, 40 steps per 1 ms sample, knee/zero crossings bisected")
    knee_expected = json.load(open(os.path.join(CASES, "simulate_quarter2_step_knee.expected.json")))
    del knee_expected["_provenance"]
    write_case("simulate_quarter2_step_knee_table",
               "simulate --damper-table @CASES@/data/knee_dyno.csv --step 0.05 --duration 3 --json",
               knee_expected,
               ["# the table's slopes are quotients of its points (a few ulps from 2800, 1100, ...), which moves",
                "# the metrics by ~1e-15 relative; the reference itself is good to ~4e-12 (see the knee case)",
                "rtol 1e-9"],
               "the knee case's RK4 reference; data/knee_dyno.csv holds points on that curve")


if __name__ == "__main__":
    main()
