#!/usr/bin/env python3
# check_svgs.py: every SVG plot the report writes carries its units and no PLplot "x10^k" multiplier.
# Writes the default study (dampspec init) and each given study with output.formats [svg], runs them, and
# in every .svg reads the text PLplot wrote: the axis titles (the font size of the rotated y-axis titles,
# which the x-axis titles share) must each end in a bracketed unit ("[mm]", "[-]" for a ratio; engineering
# units: displacements in mm and forces in kN, never a bare [m] or [N]), and no text
# may hold a multiplier ("x10" before a superscript). usage: check_svgs.py DAMPSPEC SCRATCH [STUDY.yaml ...]
# DS_SVG_SELFTEST=1 adds an axis title without a unit and a multiplier to one SVG: the check must then fail.
# SPDX-License-Identifier: MIT
import html
import os
import re
import shutil
import subprocess
import sys

dampspec, scratch, studies = sys.argv[1], sys.argv[2], sys.argv[3:]
shutil.rmtree(scratch, ignore_errors=True)
os.makedirs(scratch)
default = os.path.join(scratch, "default.yaml")
subprocess.run([dampspec, "init", default], check=True, stdout=subprocess.DEVNULL)
runs = []
for src in [default] + studies:
    text = open(src, encoding="utf-8").read()
    new, n = re.subn(r"(?m)^(\s*formats:\s*)\[[^\]]*\]", r"\1[svg]", text)
    if n != 1:
        sys.exit(f"check_svgs: {src} has no single output.formats line to set to [svg]")
    name = os.path.splitext(os.path.basename(src))[0]
    path = os.path.join(scratch, name + "_svg.yaml")
    with open(path, "w", encoding="utf-8") as f:
        f.write(new)  # (a study whose files are relative paths would need them beside it: none is given)
    out = os.path.join(scratch, name)
    subprocess.run([dampspec, "run", path, "-o", out, "--quiet"], check=True, stdout=subprocess.DEVNULL,
                   stderr=subprocess.DEVNULL)
    runs.append(out)

TEXT = re.compile(r"<text\b([^>]*)>(.*?)</text>", re.S)
failures, titles, files = [], 0, 0
for out in runs:
    svgs = sorted(f for f in os.listdir(out) if f.endswith(".svg"))
    if not svgs:
        failures.append(f"{out}: no SVG written")
    for k, svg in enumerate(svgs):
        files += 1
        doc = open(os.path.join(out, svg), encoding="utf-8").read()
        if os.environ.get("DS_SVG_SELFTEST") == "1" and k == 0 and out == runs[0]:
            doc += ('<text font-size="20" transform="matrix(0 1 1 -0 5 5)">body displacement</text>'
                    '<text font-size="20" transform="matrix(1 0 0 -1 5 5)">(x10</text>')
        texts = []
        for attrs, body in TEXT.findall(doc):
            size = re.search(r'font-size="([0-9.]+)"', attrs)
            rot = re.search(r'transform="matrix\(\s*(-?[0-9.]+)\s', attrs)
            words = html.unescape(re.sub(r"<[^>]+>", "", body)).strip()
            texts.append((float(size.group(1)) if size else 0.0, rot is not None and abs(float(rot.group(1))) < 1e-6,
                          words))
        for _, _, words in texts:
            if re.search(r"x\s*10(\^|$)|\u00d710", words):
                failures.append(f"{svg}: multiplier in '{words}'")
        rotated = [s for s, r, w in texts if r and len(w) > 3]
        if not rotated:
            failures.append(f"{svg}: no y-axis title found")
            continue
        size = max(rotated)
        for s, _, words in texts:
            if s == size and words:
                titles += 1
                if os.environ.get("DS_SVG_SHOW") == "1":
                    print(f"{svg}: {words}")
                if not re.search(r"\[[^\]]+\]$", words):
                    failures.append(f"{os.path.basename(out)}/{svg}: axis title '{words}' carries no unit")
                elif re.search(r"\[(m|N)\]$", words):  # engineering units: mm for displacements, kN for forces
                    failures.append(f"{os.path.basename(out)}/{svg}: axis title '{words}' in m or N, not mm or kN")
for f in failures:
    print("FAIL", f)
print(f"check_svgs: {files} SVG files, {titles} axis titles, {len(failures)} problems")
sys.exit(1 if failures or titles == 0 else 0)
