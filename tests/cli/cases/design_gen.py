#!/usr/bin/env python3
# design_gen.py: writes the expected value of the golden case design_linear_body_zeta independently of
# libdampspec: the c_s at which the body pole of the reference quarter car (thesis Table 3.2) has
# zeta = 0.3, from the roots of the characteristic quartic det(M s^2 + C s + K) (Durand-Kerner
# iteration in complex arithmetic) and bisection on c_s over [500, 8000] N s/m to 1e-13 relative.
# Run: python3 tests/cli/cases/design_gen.py   (not run by CI; re-run after changing the case)
# SPDX-License-Identifier: MIT
import json
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
TOOL = "tests/cli/cases/design_gen.py (Python %d.%d, quartic roots by Durand-Kerner, bisection)" % sys.version_info[:2]
MS, MU, KS, KT, CT = 439.38, 42.27, 22589.2, 200000.0, 352.27


def roots(a):
    """Roots of sum a[i] s^i (a[4] != 0) by Durand-Kerner."""
    n = len(a) - 1
    c = [x / a[n] for x in a]
    z = [complex(0.4, 0.9) ** k * 30.0 for k in range(n)]
    for _ in range(2000):
        new = []
        for i in range(n):
            p = sum(c[k] * z[i] ** k for k in range(n + 1))
            q = 1.0
            for j in range(n):
                if j != i:
                    q *= z[i] - z[j]
            new.append(z[i] - p / q)
        done = max(abs(new[i] - z[i]) for i in range(n)) < 1e-15 * max(abs(x) for x in new)
        z = new
        if done:
            break
    return z


def body_zeta(c):
    a = [KS * (KS + KT) - KS * KS, c * (KS + KT) + KS * (c + CT) - 2.0 * c * KS,
         MS * (KS + KT) + c * (c + CT) + KS * MU - c * c, MS * (c + CT) + c * MU, MS * MU]
    pairs = [r for r in roots(a) if r.imag > 1e-9 * abs(r)]
    p = min(pairs, key=abs)
    return -p.real / abs(p)


lo, hi = 500.0, 8000.0
for _ in range(200):
    mid = 0.5 * (lo + hi)
    if body_zeta(mid) < 0.3:
        lo = mid
    else:
        hi = mid
    if hi - lo < 1e-13 * hi:
        break
c = 0.5 * (lo + hi)
out = {"_provenance": TOOL, "free": [{"name": "cs", "low": 500.0, "high": 8000.0, "value": c}],
       "targets": [{"metric": "body.zeta", "op": "=", "value": 0.3, "achieved": 0.3, "binding": True}],
       "verification": {"exact": True, "feasible": True, "corners_ok": True}}
with open(os.path.join(HERE, "design_linear_body_zeta.expected.json"), "w") as f:
    json.dump(out, f, indent=1)
    f.write("\n")
print(c)
