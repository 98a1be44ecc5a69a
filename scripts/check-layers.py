#!/usr/bin/env python3
"""Checks the layering of the core library against core/layers.txt.

Every #include in core/, converter/, plugin/ and python/src/ is classified by the concept
it points to. The check fails when
  - a core file includes a concept of a higher rank, or a peer of equal rank
    (peers are independent of each other);
  - a public header (core/include) includes a private one (core/src), which
    is not installed;
  - a front end (converter/, plugin/) includes a private header;
  - an include of rfm/... names a file that does not exist;
  - a core file lies outside every concept folder.
Each problem is printed as FILE:LINE: message; the exit status is then 1.
"""
import os
import re
import sys

# The tree to check: this checkout, or the one given as the first argument
# (the tests check a copy with a deliberately upward include).
ROOT = os.path.abspath(sys.argv[1]) if len(sys.argv) > 1 else \
    os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CORE_INC = os.path.join(ROOT, 'core', 'include')
CORE_SRC = os.path.join(ROOT, 'core', 'src')
INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]([^>"]+)[>"]')
UNLAYERED = {'rfm.hpp'}  # the umbrella
GENERATED = {'version.hpp': 'util'}  # written by CMake into the build tree


def read_layers():
    ranks = {}
    with open(os.path.join(ROOT, 'core', 'layers.txt')) as f:
        for line in f:
            fields = line.split('#', 1)[0].split()
            if fields:
                ranks[fields[1]] = int(fields[0])
    return ranks


def folder_concept(rel, ranks):
    """'fit/x.hpp' -> 'fit', 'sensors/readers/x.hpp' -> 'sensors/readers'."""
    folder = os.path.dirname(rel)
    found = [c for c in ranks if folder == c or folder.startswith(c + '/')]
    return max(found, key=len) if found else None


def own_concept(path, ranks):
    """(concept, is_front_door) of a core file; concept None when outside."""
    if path.startswith(CORE_INC):
        rel = os.path.relpath(path, os.path.join(CORE_INC, 'rfm'))
        if rel in UNLAYERED:
            return 'umbrella', True
        stem = os.path.splitext(rel)[0]
        if stem in ranks:
            return stem, True
    else:
        rel = os.path.relpath(path, CORE_SRC)
    return folder_concept(rel, ranks), False


def target_concept(target, ranks):
    """(concept, public) of an included file of the core, or None."""
    if target.startswith('rfm/'):
        rel = target[len('rfm/'):]
        if rel in GENERATED:
            return GENERATED[rel], True
        if rel in UNLAYERED:
            return 'umbrella', True
        stem = os.path.splitext(rel)[0]
        if stem in ranks:
            return stem, True
        return folder_concept(rel, ranks), True
    if os.path.isfile(os.path.join(CORE_SRC, target)):
        c = folder_concept(target, ranks)
        if c is not None:
            return c, False
    return None


def check_file(path, kind, ranks, problems):
    rel_path = os.path.relpath(path, ROOT)
    if kind == 'front':
        own, door = None, False
    else:
        own, door = own_concept(path, ranks)
        if own is None:
            problems.append(f'{rel_path}:1: not inside a concept folder of core/layers.txt')
            return
    with open(path, encoding='utf-8') as f:
        for lineno, line in enumerate(f, 1):
            m = INCLUDE.match(line)
            if not m:
                continue
            target = m.group(1)
            where = f'{rel_path}:{lineno}'
            if target.startswith('rfm/') and target != 'rfm/version.hpp' and \
                    not os.path.isfile(os.path.join(CORE_INC, target)):
                problems.append(f'{where}: includes {target}, which does not exist')
                continue
            t = target_concept(target, ranks)
            if t is None:
                continue  # system, third-party or front-end-local header
            tc, public = t
            if not public and kind != 'private':
                what = 'a public header' if kind == 'public' else 'a front end'
                problems.append(f'{where}: {what} includes the private {target} '
                                '(core/src is not installed); use a public header')
                continue
            if kind == 'front' or own == 'umbrella' or tc == own:
                continue
            if door and tc == 'umbrella':
                continue
            if tc == 'umbrella':
                problems.append(f'{where}: {own} includes the umbrella {target}')
                continue
            if ranks[tc] > ranks[own]:
                problems.append(f'{where}: {own} (rank {ranks[own]}) includes {target} of the '
                                f'higher layer {tc} (rank {ranks[tc]})')
            elif ranks[tc] == ranks[own]:
                problems.append(f'{where}: {own} includes {target} of its peer {tc} (both '
                                f'rank {ranks[tc]}); peers are independent')


def main():
    ranks = read_layers()
    problems = []
    for base, kind in ((CORE_INC, 'public'), (CORE_SRC, 'private'),
                       (os.path.join(ROOT, 'converter'), 'front'),
                       (os.path.join(ROOT, 'plugin'), 'front'),
                       (os.path.join(ROOT, 'python', 'src'), 'front')):
        for dirpath, _, names in os.walk(base):
            for name in sorted(names):
                if name.endswith(('.hpp', '.cpp', '.h')):
                    check_file(os.path.join(dirpath, name), kind, ranks, problems)
    for p in problems:
        print(p)
    if problems:
        print(f'check-layers: {len(problems)} include(s) break core/layers.txt', file=sys.stderr)
        return 1
    print('check-layers: every include follows core/layers.txt')
    return 0


if __name__ == '__main__':
    sys.exit(main())
