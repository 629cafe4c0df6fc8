#!/usr/bin/env python3
# match_vary_gen.py: writes the expected values of the golden `dampspec match` and `vary` cases
# (match_*.expected.json, vary_*.expected.json beside this file), independently of libdampspec, in plain
# Python complex arithmetic: the 2-DoF quarter car's characteristic quartic (its roots by Weierstrass
# iteration + Newton), the pole condition solved in closed form for (k', c'), and the over-damping
# points as the sign changes of the quartic's discriminant (bisection). Run: python3 match_vary_gen.py
# SPDX-License-Identifier: MIT
import cmath
import json
import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
TOOL = "tests/cli/cases/match_vary_gen.py (Python %d.%d, plain complex arithmetic)" % sys.version_info[:2]

# Thesis Table 3.2 (quarter car); Table A.1 half car: m 878.76 kg, wheels 42.27 kg, c_t = 0.
MS, MU, KS, KT, CT, CS = 439.38, 42.27, 22589.2, 200000.0, 352.27, 2113.62
M_HALF = 878.76


def quartic(ms, mu, k, c, kt, ct):
    """det(M s^2 + C s + K), highest power first:
    (ms s^2 + c s + k)(mu s^2 + (c + ct) s + k + kt) - (c s + k)^2."""
    return [ms * mu, ms * (c + ct) + mu * c, ms * (k + kt) + mu * k + c * ct, c * kt + k * ct, k * kt]


def horner(a, s):
    r = 0j
    for x in a:
        r = r * s + x
    return r


def poly_roots(a):
    """Weierstrass (Durand-Kerner) on the monic polynomial, then a few Newton steps per root."""
    m = [x / a[0] for x in a]
    n = len(m) - 1
    r0 = 1.0 + max(abs(x) for x in m[1:])
    z = [r0 * cmath.exp(1j * (0.3 + 2.0 * math.pi * k / n)) for k in range(n)]
    for _ in range(5000):
        worst = 0.0
        for i in range(n):
            q = 1.0 + 0j
            for j in range(n):
                if j != i:
                    q *= z[i] - z[j]
            dz = horner(m, z[i]) / q
            z[i] -= dz
            worst = max(worst, abs(dz) / abs(z[i]))
        if worst < 1e-16:
            break
    d = [m[i] * (n - i) for i in range(n)]
    for i in range(n):
        for _ in range(4):
            z[i] -= horner(m, z[i]) / horner(d, z[i])
    return z


def body_pole(ms, mu, k, c, kt, ct):
    """The slow complex pair (im > 0) of the quarter car."""
    return min((p for p in poly_roots(quartic(ms, mu, k, c, kt, ct)) if p.imag > 0), key=abs)


def pole_placement(ms, mu, kt, ct, s):
    """(k, c) that make s a root: with T = mu s^2 + ct s + kt the quartic is ms s^2 T + P (ms s^2 + T),
    P = c s + k, so P = -ms s^2 T / (ms s^2 + T); P is linear in (k, c)."""
    t = mu * s * s + ct * s + kt
    p = -ms * s * s * t / (ms * s * s + t)
    c = p.imag / s.imag
    return p.real - c * s.real, c


def discriminant(c):
    """Discriminant of the quartic in the scaled variable s = w0 z (sign and zeros unchanged)."""
    w0 = math.sqrt(KT / MU)
    q = quartic(MS, MU, KS, c, KT, CT)
    a, b, cc, d, e = [q[i] * w0 ** (4 - i) / (MS * MU * w0 ** 4) for i in range(5)]
    return (256 * a**3 * e**3 - 192 * a**2 * b * d * e**2 - 128 * a**2 * cc**2 * e**2 + 144 * a**2 * cc * d**2 * e
            - 27 * a**2 * d**4 + 144 * a * b**2 * cc * e**2 - 6 * a * b**2 * d**2 * e - 80 * a * b * cc**2 * d * e
            + 18 * a * b * cc * d**3 + 16 * a * cc**4 * e - 4 * a * cc**3 * d**2 - 27 * b**4 * e**2
            + 18 * b**3 * cc * d * e - 4 * b**3 * d**3 - 4 * b**2 * cc**3 * e + b**2 * cc**2 * d**2)


def discriminant_roots(lo, hi, n=20000):
    out = []
    x0, d0 = lo, discriminant(lo)
    for i in range(1, n + 1):
        x1 = lo * (hi / lo) ** (i / n)
        d1 = discriminant(x1)
        if (d0 > 0) != (d1 > 0):
            a, b, da = x0, x1, d0
            for _ in range(200):
                mid = 0.5 * (a + b)
                dm = discriminant(mid)
                if (dm > 0) == (da > 0):
                    a, da = mid, dm
                else:
                    b = mid
                if b - a <= 1e-15 * b:
                    break
            out.append(0.5 * (a + b))
        x0, d0 = x1, d1
    return out


def write(name, obj, provenance):
    obj["_provenance"] = TOOL + ": " + provenance
    with open(os.path.join(HERE, name + ".expected.json"), "w") as f:
        json.dump(obj, f, indent=1)
        f.write("\n")


def pole_json(label, p):
    return {"mode": label, "target_re": p.real, "target_im": p.imag, "re": p.real, "im": p.imag}


def main():
    # 1-DoF: eq. 4.1, poles of ms s^2 + c s + k.
    r = 1.37
    s1 = (-CS + cmath.sqrt(CS * CS - 4 * MS * KS)) / (2 * MS)
    write("match_quarter1_closed_form",
          {"method": "1dof", "model": "quarter1", "mass_ratio": r,
           "new": {"ms": MS * r, "ks": KS * r, "cs": CS * r}, "body_pole": pole_json("body", s1),
           "solver": {"iterations": 0}},
          "k' = k r, c' = c r (eq. 4.1); pole (-c + sqrt(c^2 - 4 m k)) / 2m")

    # 2-DoF, linear: target from the reference quartic, (k', c') in closed form.
    s = body_pole(MS, MU, KS, CS, KT, CT)
    ms2 = 527.256
    k2, c2 = pole_placement(ms2, MU, KT, CT, s)
    write("match_quarter2_2dof",
          {"method": "2dof", "model": "quarter2", "reference": {"ms": MS, "ks": KS, "cs": CS},
           "new": {"ms": ms2, "ks": k2, "cs": c2, "damper": {"kind": "linear", "gain": c2 / CS}},
           "body_pole": pole_json("body", s)},
          "body pole of the reference quartic; k', c' from P = -ms s^2 T / (ms s^2 + T)")

    # Knee curve: linearised c_ref = (3000 + 1500) / 2, gain = c' / c_ref on every slope.
    c_ref = 0.5 * (3000.0 + 1500.0)
    sk = body_pole(MS, MU, KS, c_ref, KT, CT)
    kk, ck = pole_placement(MS * 1.2, MU, KT, CT, sk)
    write("match_quarter2_knee",
          {"method": "2dof", "new": {"ms": MS * 1.2, "ks": kk, "cs": ck, "damper": {"kind": "knee", "gain": ck / c_ref}},
           "body_pole": pole_json("body", sk)},
          "as match_quarter2_2dof with c = (3000 + 1500)/2 N s/m (linearisation at v = 0)")

    # Half-roll, symmetric: bounce = quarter car of half the body on one side (c_t = 0).
    sh = body_pole(M_HALF / 2, MU, KS, CS, KT, 0.0)
    kh, ch = pole_placement(1.25 * M_HALF / 2, MU, KT, 0.0, sh)
    write("match_half_roll_bounce",
          {"method": "2dof", "model": "half-roll", "new": {"m": 1.25 * M_HALF, "k": kh, "cs": ch},
           "body_pole": pole_json("bounce", sh)},
          "symmetric half car: bounce = quarter car m/2, m_1, k, k_t, c_t = 0; closed-form pole placement")

    # vary cs: over-damping points = discriminant sign changes.
    xs = discriminant_roots(300.0, 30000.0)
    assert len(xs) == 3, xs
    write("vary_cs_overdamping",
          {"param": "cs", "spacing": "log", "keep_body": False,
           "overdamped": [{"mode": "wheel_hop", "at": xs[0], "overdamped": "above"},
                          {"mode": "body", "at": xs[1], "overdamped": "above"},
                          {"mode": "body_and_wheel_on_tyre", "at": xs[2], "overdamped": "below"}]},
          "sign changes of the quartic's discriminant over c_s 300..30000 N s/m (20000-point log scan, bisection)")

    # vary ms with the body matched: closed-form (k', c') at each mass.
    pts = []
    for m in (300.0, 500.0, 700.0, 900.0):
        k, c = pole_placement(m, MU, KT, CT, s)
        pts.append({"value": m, "ks": k, "cs": c})
    write("vary_ms_keep_body", {"param": "ms", "keep_body": True, "points": pts, "overdamped": []},
          "closed-form pole placement of the reference body pole at each sprung mass")


if __name__ == "__main__":
    main()
