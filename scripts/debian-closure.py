#!/usr/bin/env python3
"""debian-closure.py PACKAGES_XZ ROOT... [--llvm N]: the pool paths of ROOT and of every
package they depend on (Depends and Pre-Depends, the first of each alternative), as far as
the index PACKAGES_XZ (a suite's Packages.xz) lists them; one a line, ROOT's first. A
dependency the index does not list is left to the host. With --llvm N it prints nothing
unless the first ROOT is Mesa 25 built against LLVM N (the benchmark rounds measured 25.0)."""
import lzma
import re
import sys

# Packages only maintainer scripts need; a program that is run, not installed, needs none.
SKIP = {'debconf', 'debconf-2.0', 'gcc-14-base', 'usr-is-merged', 'base-files'}


def main(argv):
    llvm = None
    if '--llvm' in argv:
        at = argv.index('--llvm')
        if at + 1 >= len(argv):
            sys.exit(__doc__)
        llvm = argv[at + 1]
        argv = argv[:at] + argv[at + 2:]
    if len(argv) < 2:
        sys.exit(__doc__)
    try:
        stanzas = lzma.open(argv[0]).read().decode().split('\n\n')
    except (OSError, lzma.LZMAError) as e:
        sys.exit(f'debian-closure: cannot read the index {argv[0]}: {e}')
    index = {}
    for text in stanzas:
        fields = dict(line.split(': ', 1) for line in text.split('\n') if ': ' in line and not line.startswith(' '))
        if 'Package' not in fields:
            continue
        index.setdefault(fields['Package'], fields)
        for provided in fields.get('Provides', '').split(','):
            if provided.strip():
                index.setdefault(provided.strip().split(' ')[0], fields)
    roots = argv[1:]
    first = index.get(roots[0])
    if llvm and not (first and first['Version'].startswith('25.') and f'libllvm{llvm}' in first.get('Depends', '')):
        return
    seen, todo = set(), list(reversed(roots))
    while todo:
        entry = index.get(todo.pop())
        if entry is None or entry['Package'] in seen or entry['Package'] in SKIP:
            continue
        seen.add(entry['Package'])
        print(entry['Filename'])
        depends = entry.get('Pre-Depends', '') + ',' + entry.get('Depends', '')
        for alternatives in depends.split(','):
            name = re.split(r'[ :(]', alternatives.split('|')[0].strip())[0]
            if name:
                todo.append(name)


if __name__ == '__main__':
    main(sys.argv[1:])
