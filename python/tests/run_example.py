#!/usr/bin/python3
"""Runs one example of examples/ (or the README's Python block) in its own temporary
directory, as CTest's python_example_* tests do, and checks that it drew its figure.

    run_example.py EXAMPLE.py [ARG ...]     the example with OUT_DIR=the temporary directory, then ARGs
    run_example.py --readme README.md       the block after <!-- python-example --> (run in that directory)
"""

import glob
import os
import subprocess
import sys
import tempfile


def readme_block(path):
    lines = open(path, encoding="utf-8").read().splitlines()
    start = lines.index("<!-- python-example -->")
    block = []
    for line in lines[start + 1:]:
        if block and not line.startswith("    "):
            break
        if line.startswith("    "):
            block.append(line[4:])
    return "\n".join(l for l in block if not l.startswith("export ")) + "\n"


def main():
    with tempfile.TemporaryDirectory(prefix="heli_example_") as out:
        if sys.argv[1] == "--readme":
            script = os.path.join(out, "readme.py")
            with open(script, "w", encoding="utf-8") as f:
                f.write(readme_block(sys.argv[2]))
            command = [sys.executable, script]
        else:
            command = [sys.executable, os.path.abspath(sys.argv[1]), out] + sys.argv[2:]
        done = subprocess.run(command, cwd=out)
        if done.returncode != 0:
            return done.returncode
        figures = glob.glob(os.path.join(out, "*.png"))
        if not figures:
            print("no figure written in %s" % out)
            return 1
        print("figures: %s" % ", ".join(os.path.basename(f) for f in figures))
    return 0


if __name__ == "__main__":
    sys.exit(main())
