#!/usr/bin/env python3
# deviation.py: the measured agreement of each golden CLI case with its independent expectation: runs the
# case and prints the largest relative deviation over the expected numbers (absolute where expected 0).
# Usage: python3 tests/cli/deviation.py BUILD_DIR [CASE_PREFIX]
# SPDX-License-Identifier: MIT
import glob
import json
import os
import shlex
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))


def worst(expected, actual, path=""):
    """(deviation, path) of the worst number; keys starting with '_' are notes."""
    best = (0.0, "")
    if isinstance(expected, dict):
        for k, v in expected.items():
            if not k.startswith("_") and isinstance(actual, dict) and k in actual:
                best = max(best, worst(v, actual[k], path + "." + k))
    elif isinstance(expected, list) and isinstance(actual, list):
        for i, (e, a) in enumerate(zip(expected, actual)):
            best = max(best, worst(e, a, "%s[%d]" % (path, i)))
    elif isinstance(expected, (int, float)) and not isinstance(expected, bool) and isinstance(actual, (int, float)):
        d = abs(actual - expected) / abs(expected) if expected != 0 else abs(actual)
        best = (d, path)
    return best


def main():
    if len(sys.argv) < 2:
        print("usage: deviation.py BUILD_DIR [CASE_PREFIX]")
        return 2
    prog = os.path.join(os.path.abspath(sys.argv[1]), "dampspec")
    prefix = sys.argv[2] if len(sys.argv) > 2 else ""
    cases = os.path.join(HERE, "cases")
    out = tempfile.mkdtemp(prefix="ds_deviation_")
    for exp_path in sorted(glob.glob(os.path.join(cases, prefix + "*.expected.json"))):
        name = os.path.basename(exp_path)[: -len(".expected.json")]
        text = open(os.path.join(cases, name + ".args")).read()
        text = text.replace("@DATA@", os.path.join(HERE, "..")).replace("@CASES@", cases).replace("@OUT@", out)
        r = subprocess.run([prog] + shlex.split(text, comments=True), capture_output=True, text=True)
        try:
            d, where = worst(json.load(open(exp_path)), json.loads(r.stdout))
            print("%-45s %.2e  at %s" % (name, d, where))
        except ValueError:
            print("%-45s no JSON on stdout (exit %d)" % (name, r.returncode))
    return 0


if __name__ == "__main__":
    sys.exit(main())
