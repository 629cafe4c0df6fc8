#!/usr/bin/env python3
"""folder_size.py DIR LIMIT_BYTES: exit 0 if the files below DIR add up to at most LIMIT_BYTES, else 1;
prints the total and the five largest files either way (a default `dampspec run` must stay small)."""
import os
import sys

def main():
    root, limit = sys.argv[1], int(float(sys.argv[2]))
    sizes = []
    for d, _, files in os.walk(root):
        for f in files:
            p = os.path.join(d, f)
            sizes.append((os.path.getsize(p), os.path.relpath(p, root)))
    if not sizes:
        print(f'{root}: no files (did the run that writes it pass?)')
        return 1
    total = sum(s for s, _ in sizes)
    print(f'{root}: {len(sizes)} files, {total} bytes (limit {limit})')
    for s, p in sorted(sizes, reverse=True)[:5]:
        print(f'  {s:>10} {p}')
    return 0 if total <= limit else 1

if __name__ == '__main__':
    sys.exit(main())
