#!/usr/bin/python3
"""The architecture of docs/architecture.md, held (CTest: architecture).

Reads every #include of the hand-written C++ and the generated code and checks:
  * each layer includes only the layers it may use (one way, no cycles);
  * the flight library (flight/) includes only the generated code;
  * control and estimation reach no YAML and no scenario header, even transitively (the
    code that flies takes plain option structs);
  * identification reaches no simulator header, even transitively (it depends on I/O and
    the model, not on the simulated world);
  * no folder of hand-written code holds more than 25 files.

Usage: architecture_test.py SOURCE_DIR
"""

import os
import re
import sys

# What each folder's files may include (project folders; system headers are free except
# yaml-cpp, checked below).  A folder always may include itself.
ALLOWED = {
    'generated': [],
    # The flight library (flight/, its C interface flight/c_api/): the generated code only.
    'flight': ['generated'],
    'runtime/common': ['generated', 'flight'],
    'runtime/io': ['generated', 'flight', 'runtime/common'],
    'runtime/model': ['generated', 'flight', 'runtime/common', 'runtime/io'],
    'runtime/control': ['generated', 'flight', 'runtime/common', 'runtime/model'],
    'runtime/estimation': ['generated', 'flight', 'runtime/common', 'runtime/model', 'runtime/control'],
    'runtime/simulation': ['generated', 'flight', 'runtime/common', 'runtime/io', 'runtime/model', 'runtime/control',
                           'runtime/estimation'],
    'runtime/scenario': ['generated', 'flight', 'runtime/common', 'runtime/io', 'runtime/model', 'runtime/control',
                         'runtime/estimation', 'runtime/simulation'],
    'runtime/tuning': ['generated', 'flight', 'runtime/common', 'runtime/io', 'runtime/model', 'runtime/control',
                       'runtime/estimation', 'runtime/simulation', 'runtime/scenario'],
    'runtime/campaign': ['generated', 'flight', 'runtime/common', 'runtime/io', 'runtime/model', 'runtime/control',
                         'runtime/estimation', 'runtime/simulation', 'runtime/scenario'],
    'identification': ['generated', 'flight', 'runtime/common', 'runtime/io', 'runtime/model'],
}
# Folders whose code flies: no YAML, no scenario, nothing that reads files, transitively.
FLIGHT_SIDE = ['flight', 'runtime/control', 'runtime/estimation']
FORBIDDEN_FOR_FLIGHT = re.compile(r'^(yaml-cpp/|runtime/io/|runtime/scenario/|runtime/simulation/)')
# Identification must not reach the simulated world.
FORBIDDEN_FOR_IDENTIFICATION = re.compile(r'^(runtime/simulation/|runtime/scenario/|runtime/campaign/|runtime/tuning/)')
MAX_FILES_PER_FOLDER = 25
HAND_WRITTEN_ROOTS = ['flight', 'runtime', 'identification', 'apps', 'tests', 'bench', 'fuzz', 'firmware', 'python']
NOT_CODE = {'corpus', 'golden', 'fuzz_regressions', 'mappings', 'report', 'downstream', '__pycache__'}

INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]([^>"]+)[>"]', re.M)


def folder_of(path):
    """The layer folder of a repository path (runtime/<feature>, identification, generated)."""
    parts = path.split('/')
    if parts[0] == 'runtime' and len(parts) > 2:
        return 'runtime/' + parts[1]
    if parts[0] in ('identification', 'generated', 'flight'):
        return parts[0]
    return None


def main():
    root = os.path.abspath(sys.argv[1])
    includes = {}
    for top in ['generated', 'flight', 'runtime', 'identification']:
        for folder, _, files in os.walk(os.path.join(root, top)):
            for name in files:
                if not name.endswith(('.h', '.cc')):
                    continue
                path = os.path.relpath(os.path.join(folder, name), root)
                text = open(os.path.join(root, path), encoding='utf-8').read()
                includes[path] = INCLUDE.findall(text)
    problems = []
    for path, targets in sorted(includes.items()):
        mine = folder_of(path)
        if mine is None or mine not in ALLOWED:
            if mine is not None:
                problems.append('%s: folder %s is not in the architecture (tests/architecture_test.py)' % (path, mine))
            continue
        for target in targets:
            theirs = folder_of(target)
            if theirs is None or theirs == mine:
                continue
            if theirs not in ALLOWED[mine]:
                problems.append('%s includes %s: %s may not use %s' % (path, target, mine, theirs))

    def closure(path):
        seen, stack, via = set(), [path], {path: None}
        while stack:
            p = stack.pop()
            for t in includes.get(p, []):
                if t not in seen:
                    seen.add(t)
                    via.setdefault(t, p)
                    stack.append(t)
        return seen, via

    def chain(via, target):
        links = [target]
        while via.get(links[-1]) is not None:
            links.append(via[links[-1]])
        return ' <- '.join(links)

    for path in sorted(includes):
        mine = folder_of(path)
        rule = None
        if mine in FLIGHT_SIDE:
            rule = FORBIDDEN_FOR_FLIGHT
        elif mine == 'identification':
            rule = FORBIDDEN_FOR_IDENTIFICATION
        if rule is None:
            continue
        reached, via = closure(path)
        for target in sorted(reached):
            if rule.match(target):
                problems.append('%s reaches %s: %s' % (path, target, chain(via, target)))
                break

    for top in HAND_WRITTEN_ROOTS:
        for folder, dirs, files in os.walk(os.path.join(root, top)):
            dirs[:] = [d for d in dirs if d not in NOT_CODE]
            if len(files) > MAX_FILES_PER_FOLDER:
                problems.append('%s holds %d files (at most %d: split it by feature)'
                                % (os.path.relpath(folder, root), len(files), MAX_FILES_PER_FOLDER))

    for p in problems:
        print('architecture: ' + p, file=sys.stderr)
    if problems:
        return 1
    print('architecture: %d files, layers one way, flight side free of YAML and scenarios, identification '
          'free of the simulator, every folder within %d files' % (len(includes), MAX_FILES_PER_FOLDER))
    return 0


if __name__ == '__main__':
    sys.exit(main())
