#!/usr/bin/env python3
"""Regenerates tests/ref/weighting_iso2631.csv: |Wk(f)| and |Wd(f)| of ISO 2631-1 at the exact one-third
octave centres f = 10^(k/10) Hz, k = -3..19 (0.5 to 80 Hz), evaluated here independently of the C code:
each filter of the standard's Annex A is written as a ratio of polynomials in s = i 2 pi f (written out
as numerator and denominator coefficient lists and evaluated with Python's complex arithmetic), then
multiplied. Not run by CI; run it by hand: python3 tests/ref/gen/weighting_iso2631.py > tests/ref/weighting_iso2631.csv
"""
import math

def poly(coeffs, s):
    """coeffs[0] + coeffs[1] s + coeffs[2] s^2 + ..."""
    return sum(c * s ** k for k, c in enumerate(coeffs))

def weighting(f, f1, f2, f3, f4, q4, f5=None, q5=None, f6=None, q6=None):
    s = 2j * math.pi * f
    w1, w2, w3, w4 = (2 * math.pi * x for x in (f1, f2, f3, f4))
    # high pass s^2 / (s^2 + sqrt2 w1 s + w1^2); low pass w2^2 / (s^2 + sqrt2 w2 s + w2^2)
    hh = poly([0, 0, 1], s) / poly([w1 * w1, math.sqrt(2) * w1, 1], s)
    hl = poly([w2 * w2], s) / poly([w2 * w2, math.sqrt(2) * w2, 1], s)
    # a-v transition: (s + w3) w4^2 / (w3 (s^2 + w4/q4 s + w4^2))
    ht = poly([w3 * w4 * w4, w4 * w4], s) / (w3 * poly([w4 * w4, w4 / q4, 1], s))
    hs = 1
    if f5 is not None:
        w5, w6 = 2 * math.pi * f5, 2 * math.pi * f6
        # upward step: (s^2 + w5/q5 s + w5^2) / (s^2 + w6/q6 s + w6^2)
        hs = poly([w5 * w5, w5 / q5, 1], s) / poly([w6 * w6, w6 / q6, 1], s)
    return abs(hh * hl * ht * hs)

print("# |W(f)| of ISO 2631-1 Wk and Wd at exact 1/3-octave centres; tests/ref/gen/weighting_iso2631.py")
print("frequency_hz,wk,wd")
for k in range(-3, 20):
    f = 10 ** (k / 10)
    wk = weighting(f, 0.4, 100, 12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91)
    wd = weighting(f, 0.4, 100, 2.0, 2.0, 0.63)
    print(f"{f!r},{wk!r},{wd!r}")
