#!/usr/bin/python3
"""check_layers.py: the build's layering rule, checked on the sources: core <- analysis <- io <- front ends.

Every public header include/dampspec/X.h belongs to the lowest layer whose sources define it: the layer of
src/LAYER/X.c if there is one, else the layer whose sources define the first function X.h declares
(export.h, which declares none, is core; the umbrella dampspec.h is the top). A file of layer L (src/L/*.c and *.h, and the public headers of
L) may include only public headers of L or below, and quoted private headers of its own folder. Prints one
line per violation and exits 1 if there is any. --self-test: an upward include must be caught.

usage: check_layers.py ROOT | --self-test
"""
import os
import re
import sys
import tempfile

LAYERS = ["core", "analysis", "io"]
INCLUDE_PUBLIC = re.compile(r'^\s*#\s*include\s*<dampspec/([A-Za-z0-9_]+)\.h>', re.M)
INCLUDE_QUOTED = re.compile(r'^\s*#\s*include\s*"([^"]+)"', re.M)
DECL = re.compile(r'^DS_API\s+[^;(]*?\b([a-z_][a-z0-9_]*)\s*\(', re.M)


def header_layers(root):
    src = os.path.join(root, "src")
    inc = os.path.join(root, "include", "dampspec")
    sources = {}
    for layer in LAYERS:
        d = os.path.join(src, layer)
        for f in sorted(os.listdir(d)) if os.path.isdir(d) else []:
            if f.endswith(".c"):
                with open(os.path.join(d, f), encoding="utf-8") as fh:
                    sources[(layer, f)] = fh.read()
    result = {}
    for h in sorted(os.listdir(inc)):
        if not h.endswith(".h"):
            continue
        stem = h[:-2]
        layer = next((l for l in LAYERS if (l, stem + ".c") in sources), None)
        if layer is None:
            with open(os.path.join(inc, h), encoding="utf-8") as fh:
                names = DECL.findall(fh.read())
            for name in names:
                define = re.compile(r'^[a-z_][^;\n]*\b%s\s*\([^;]*$' % re.escape(name), re.M)
                layer = next((l for (l, _), text in sources.items() if define.search(text)), None)
                if layer is not None:
                    break
        result[stem] = layer if layer is not None else "core"
    if "dampspec" in result:
        result["dampspec"] = LAYERS[-1]  # the umbrella header sits on top of every layer
    return result


def check(root):
    layers = header_layers(root)
    rank = {l: i for i, l in enumerate(LAYERS)}
    bad = []

    def scan(path, layer, own_dir):
        with open(path, encoding="utf-8") as fh:
            text = fh.read()
        rel = os.path.relpath(path, root)
        for m in INCLUDE_PUBLIC.finditer(text):
            h = m.group(1)
            hl = layers.get(h)
            if hl is not None and rank[hl] > rank[layer]:
                bad.append("%s (%s) includes <dampspec/%s.h> of the higher layer %s" % (rel, layer, h, hl))
        for m in INCLUDE_QUOTED.finditer(text):
            q = m.group(1)
            if own_dir is None or "/" in q or not os.path.exists(os.path.join(own_dir, q)):
                bad.append('%s (%s) includes "%s", not a private header of its own folder' % (rel, layer, q))

    for layer in LAYERS:
        d = os.path.join(root, "src", layer)
        for f in sorted(os.listdir(d)) if os.path.isdir(d) else []:
            if f.endswith((".c", ".h")):
                scan(os.path.join(d, f), layer, d)
    inc = os.path.join(root, "include", "dampspec")
    for stem, layer in sorted(layers.items()):
        scan(os.path.join(inc, stem + ".h"), layer, None)
    return bad


def self_test():
    with tempfile.TemporaryDirectory() as t:
        for layer in LAYERS:
            os.makedirs(os.path.join(t, "src", layer))
        os.makedirs(os.path.join(t, "include", "dampspec"))
        files = {
            "include/dampspec/low.h": "DS_API int ds_low(void);\n",
            "include/dampspec/high.h": "#include <dampspec/low.h>\nDS_API int ds_high(void);\n",
            "src/core/low.c": "#include <dampspec/low.h>\n#include <dampspec/high.h>\nint ds_low(void)\n{\n}\n",
            "src/io/high.c": "#include <dampspec/high.h>\n#include \"../core/x.h\"\nint ds_high(void)\n{\n}\n",
        }
        for p, text in files.items():
            with open(os.path.join(t, p), "w", encoding="utf-8") as fh:
                fh.write(text)
        bad = check(t)
        want = ["src/core/low.c (core) includes <dampspec/high.h> of the higher layer io",
                'src/io/high.c (io) includes "../core/x.h", not a private header of its own folder']
        if bad != want:
            print("check_layers self-test: expected\n  %s\ngot\n  %s" % ("\n  ".join(want), "\n  ".join(bad)))
            return 1
    print("check_layers self-test: an upward include and a reach into another folder are caught")
    return 0


def main():
    if len(sys.argv) == 2 and sys.argv[1] == "--self-test":
        return self_test()
    if len(sys.argv) != 2:
        print(__doc__.strip().splitlines()[-1], file=sys.stderr)
        return 2
    bad = check(sys.argv[1])
    for line in bad:
        print("layering: " + line)
    if not bad:
        print("layering: every include runs down (core <- analysis <- io)")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
