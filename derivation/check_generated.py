#!/usr/bin/python3
"""Checks of the generated code, run by CTest.

  check_generated.py up-to-date --committed generated/
      Regenerates into a temporary directory and fails, printing a unified diff, if a
      committed file differs from it, is missing, or is stale (no longer generated).
  check_generated.py deterministic
      Generates twice with different PYTHONHASHSEED values and compares the bytes.
"""

import argparse
import difflib
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
GENERATOR = os.path.join(HERE, 'generate.py')


def generate(out_dir, hash_seed=None):
    env = dict(os.environ)
    if hash_seed is not None:
        env['PYTHONHASHSEED'] = str(hash_seed)
    subprocess.run([sys.executable, GENERATOR, '--out', out_dir], check=True, env=env)


def tree(root):
    files = {}
    for base, _, names in os.walk(root):
        for name in names:
            path = os.path.join(base, name)
            with open(path, 'rb') as handle:
                files[os.path.relpath(path, root)] = handle.read()
    return files


def compare(expected_dir, actual_dir, expected_label, actual_label):
    """Prints every difference; returns the number of differing files."""
    expected, actual = tree(expected_dir), tree(actual_dir)
    problems = 0
    for rel in sorted(set(expected) | set(actual)):
        if rel not in actual:
            print('STALE: %s/%s is no longer generated (delete it or regenerate)' % (
                expected_label, rel))
            problems += 1
        elif rel not in expected:
            print('MISSING: %s/%s is generated but not present' % (expected_label, rel))
            problems += 1
        elif expected[rel] != actual[rel]:
            problems += 1
            diff = difflib.unified_diff(
                expected[rel].decode('utf-8', 'replace').splitlines(keepends=True),
                actual[rel].decode('utf-8', 'replace').splitlines(keepends=True),
                fromfile='%s/%s' % (expected_label, rel), tofile='%s/%s' % (actual_label, rel))
            lines = list(diff)
            sys.stdout.writelines(lines[:200])
            if len(lines) > 200:
                print('... (%d more diff lines)' % (len(lines) - 200))
    return problems


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('check', choices=['up-to-date', 'deterministic'])
    parser.add_argument('--committed', help='committed generated/ directory (up-to-date)')
    args = parser.parse_args()
    with tempfile.TemporaryDirectory(prefix='heli-codegen-') as tmp:
        if args.check == 'up-to-date':
            if not args.committed:
                parser.error('up-to-date needs --committed')
            fresh = os.path.join(tmp, 'fresh')
            generate(fresh)
            problems = compare(args.committed, fresh, 'generated', 'regenerated')
            if problems:
                print('\n%d generated file(s) out of date. Run `cmake --build build --target '
                      'regenerate` and commit generated/ with the derivation change.' % problems)
                return 1
            print('generated/ is up to date (%d files)' % len(tree(fresh)))
        else:
            first, second = os.path.join(tmp, 'seed1'), os.path.join(tmp, 'seed2')
            generate(first, hash_seed=1)
            generate(second, hash_seed=2)
            problems = compare(first, second, 'PYTHONHASHSEED=1', 'PYTHONHASHSEED=2')
            if problems:
                print('\ncode generation is not deterministic: %d file(s) differ' % problems)
                return 1
            print('generation is deterministic (%d files identical)' % len(tree(first)))
    return 0


if __name__ == '__main__':
    sys.exit(main())
