#!/usr/bin/env python3
"""check_links.py: every relative link in README.md and docs/*.md resolves to a file inside the
repository, and no user-facing text points outside it (into a sibling folder such as ../shared).
Usage: check_links.py REPO_ROOT [--self-test]. Exit 0 when clean, 1 listing each bad link."""
import os
import re
import sys

LINK = re.compile(r'\[[^\]]*\]\(([^)\s]+)\)')


def bad_links(root):
    """(file, link, why) for every link that does not resolve inside root."""
    root = os.path.realpath(root)
    pages = [os.path.join(root, 'README.md')]
    docs = os.path.join(root, 'docs')
    if os.path.isdir(docs):
        pages += [os.path.join(docs, f) for f in sorted(os.listdir(docs)) if f.endswith('.md')]
    out = []
    for page in pages:
        text = open(page, encoding='utf-8').read()
        rel = os.path.relpath(page, root)
        if '../shared' in text:
            out.append((rel, '../shared', 'points outside the repository'))
        for link in LINK.findall(text):
            if re.match(r'^[a-z]+:', link) or link.startswith('#'):
                continue  # external or in-page anchors
            target = os.path.realpath(os.path.join(os.path.dirname(page), link.split('#')[0]))
            if not target.startswith(root + os.sep):
                out.append((rel, link, 'leaves the repository'))
            elif not os.path.exists(target):
                out.append((rel, link, 'does not exist'))
    return out


def self_test():
    """The checker must flag a missing target and a link out of the tree."""
    import tempfile
    with tempfile.TemporaryDirectory() as d:
        os.mkdir(os.path.join(d, 'docs'))
        open(os.path.join(d, 'README.md'), 'w').write('[ok](docs/a.md) [gone](docs/b.md) [out](../x.md)\n')
        open(os.path.join(d, 'docs', 'a.md'), 'w').write('[back](../README.md)\n')
        found = {link for _, link, _ in bad_links(d)}
        return found == {'docs/b.md', '../x.md'}


def main():
    if '--self-test' in sys.argv:
        ok = self_test()
        print('self-test', 'passed' if ok else 'FAILED')
        return 0 if ok else 1
    bad = bad_links(sys.argv[1])
    for page, link, why in bad:
        print(f'{page}: {link}: {why}')
    print(f'{len(bad)} bad links')
    return 1 if bad else 0


if __name__ == '__main__':
    sys.exit(main())
