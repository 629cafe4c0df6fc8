#!/usr/bin/env python3
# perturb.py: shows that every number of the golden CLI cases is checked (STYLE 6: a new test is seen
# failing once), by moving each one in turn and reporting the perturbations that still pass.
# Usage: python3 tests/cli/perturb.py BUILD_DIR [CASE_PREFIX] [FACTOR]   (default factor 50)
# SPDX-License-Identifier: MIT
"""For every number of every <case>.expected.json, run the case once with that number moved by FACTOR
times the case's rtol (an expected 0 becomes 1e-6). A survivor means the value is not really checked,
or its per-path tolerance in <case>.tol is looser than FACTOR * rtol on purpose. Works on a copy of the
cases in a temporary folder; the tree is not touched."""
import glob
import json
import os
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))


def case_rtol(tol_path):
    rtol = 1e-9
    if os.path.exists(tol_path):
        for line in open(tol_path):
            words = line.split("#")[0].split()
            if len(words) == 2 and words[0] == "rtol":
                rtol = float(words[1])
    return rtol


def number_paths(obj, path=()):
    if isinstance(obj, dict):
        for k, v in obj.items():
            if not k.startswith("_"):
                yield from number_paths(v, path + (k,))
    elif isinstance(obj, list):
        for i, v in enumerate(obj):
            yield from number_paths(v, path + (i,))
    elif isinstance(obj, (int, float)) and not isinstance(obj, bool):
        yield path


def main():
    if len(sys.argv) < 2:
        print("usage: perturb.py BUILD_DIR [CASE_PREFIX] [FACTOR]")
        return 2
    build = os.path.abspath(sys.argv[1])
    prefix = sys.argv[2] if len(sys.argv) > 2 else ""
    factor = float(sys.argv[3]) if len(sys.argv) > 3 else 50.0
    golden = os.path.join(build, "tests", "cli", "dampspec_golden")
    prog = os.path.join(build, "dampspec")
    work = tempfile.mkdtemp(prefix="ds_perturb_")
    cases = os.path.join(work, "cases")
    shutil.copytree(os.path.join(HERE, "cases"), cases)
    survivors = 0
    for exp_path in sorted(glob.glob(os.path.join(cases, prefix + "*.expected.json"))):
        name = os.path.basename(exp_path)[: -len(".expected.json")]
        original = open(exp_path).read()
        rtol = case_rtol(os.path.join(cases, name + ".tol"))
        paths = list(number_paths(json.loads(original)))
        alive = []
        for p in paths:
            tree = json.loads(original)
            node = tree
            for k in p[:-1]:
                node = node[k]
            x = node[p[-1]]
            node[p[-1]] = x * (1 + factor * rtol) if x != 0 else 1e-6
            with open(exp_path, "w") as f:
                json.dump(tree, f)
            r = subprocess.run([golden, prog, cases, name, os.path.join(HERE, ".."), os.path.join(work, "out_" + name)],
                               capture_output=True)
            if r.returncode == 0:
                alive.append(".".join(str(k) for k in p))
        with open(exp_path, "w") as f:
            f.write(original)
        survivors += len(alive)
        print("%-40s %4d numbers, %d perturbations passed%s" % (name, len(paths), len(alive),
                                                                 (": " + ", ".join(alive)) if alive else ""))
    shutil.rmtree(work)
    return 0


if __name__ == "__main__":
    sys.exit(main())
