#!/usr/bin/env python3
# vary_half_roll_gen.py: writes vary_half_roll_coarse_grid.expected.json, the over-damping points of the
# symmetric half car in roll (thesis Table A.1: m 878.76 kg, I_x 820 kg m^2, wheels 42.27 kg, k 22589.2 N/m,
# k_t 200000 N/m, c_t 0, b_1 = b_2 = 0.7 m, k_R 0) as c varies, independently of libdampspec. By symmetry
# the car splits into two quarter cars: bounce (half the body, m/2, on one side) and roll (the mount
# displacement b phi: body mass I_x / (2 b^2), spring k + k_R / (2 b^2)), each with the wheel m_1, k_t.
# A pole pair turns real where the discriminant of that quarter car's characteristic quartic changes sign
# (plain Python, scan + bisection). Run: python3 vary_half_roll_gen.py
# SPDX-License-Identifier: MIT
import json
import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
TOOL = "tests/cli/cases/vary_half_roll_gen.py (Python %d.%d, plain float arithmetic)" % sys.version_info[:2]

M, IX, MU, K, KT, CT, B, KR = 878.76, 820.0, 42.27, 22589.2, 200000.0, 0.0, 0.7, 0.0


def quartic(ms, mu, k, c, kt, ct):
    """det(M s^2 + C s + K) of a quarter car, highest power first:
    (ms s^2 + c s + k)(mu s^2 + (c + ct) s + k + kt) - (c s + k)^2."""
    return [ms * mu, ms * (c + ct) + mu * c, ms * (k + kt) + mu * k + c * ct, c * kt + k * ct, k * kt]


def discriminant(q):
    """Discriminant of a s^4 + b s^3 + c s^2 + d s + e, in the variable scaled by sqrt(kt/mu) (its sign
    and zeros are unchanged, and the terms stay near 1)."""
    w0 = math.sqrt(KT / MU)
    a, b, cc, d, e = [q[i] * w0 ** (4 - i) / (q[0] * w0 ** 4) for i in range(5)]
    return (256 * a**3 * e**3 - 192 * a**2 * b * d * e**2 - 128 * a**2 * cc**2 * e**2 + 144 * a**2 * cc * d**2 * e
            - 27 * a**2 * d**4 + 144 * a * b**2 * cc * e**2 - 6 * a * b**2 * d**2 * e - 80 * a * b * cc**2 * d * e
            + 18 * a * b * cc * d**3 + 16 * a * cc**4 * e - 4 * a * cc**3 * d**2 - 27 * b**4 * e**2
            + 18 * b**3 * cc * d * e - 4 * b**3 * d**3 - 4 * b**2 * cc**3 * e + b**2 * cc**2 * d**2)


def sign_changes(f, lo, hi, n=40000):
    out = []
    x0, d0 = lo, f(lo)
    for i in range(1, n + 1):
        x1 = lo + (hi - lo) * i / n
        d1 = f(x1)
        if (d0 > 0) != (d1 > 0):
            a, b, da = x0, x1, d0
            for _ in range(200):
                mid = 0.5 * (a + b)
                dm = f(mid)
                if (dm > 0) == (da > 0):
                    a, da = mid, dm
                else:
                    b = mid
                if b - a <= 1e-15 * b:
                    break
            out.append((0.5 * (a + b), d0 > 0))
        x0, d0 = x1, d1
    return out


def main():
    lo, hi = 500.0, 20000.0
    bounce = lambda c: discriminant(quartic(M / 2, MU, K, c, KT, CT))
    roll = lambda c: discriminant(quartic(IX / (2 * B * B), MU, K + KR / (2 * B * B), c, KT, CT))
    found = [(x, "bounce") for x, _ in sign_changes(bounce, lo, hi)] + [(x, "roll") for x, _ in sign_changes(roll, lo, hi)]
    found.sort()
    ats = [x for x, _ in found]
    obj = {"param": "cs", "spacing": "linear", "keep_body": False,
           "overdamped": [{"at": x} for x in ats],
           "_provenance": TOOL + ": discriminant sign changes of the bounce quarter car (m/2) and the roll quarter "
                          "car (I_x/(2 b^2)) over c 500..20000 N s/m (40000-point scan, bisection); "
                          "subsystems: " + ", ".join("%s %.10g" % (w, x) for x, w in found)}
    with open(os.path.join(HERE, "vary_half_roll_coarse_grid.expected.json"), "w") as f:
        json.dump(obj, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main()
