"""clang-format, pinned, with the generated code's own style (generated.clang-format).

Generated text is laid out by clang-format so that every line stays readable (without it
the statements of the functions without CSE ran to 23 000 characters).  Like SymPy, the
formatter is pinned: another clang-format version may lay out code differently, and the
committed files must not depend on the machine that regenerated them.
"""

import os
import re
import shutil
import subprocess

REQUIRED_MAJOR_VERSION = 14  # Debian 12's clang-format (package clang-format / clang-format-14)
STYLE = os.path.join(os.path.dirname(os.path.abspath(__file__)), 'generated.clang-format')


class FormatterError(RuntimeError):
    pass


def find_clang_format():
    """The clang-format executable to use, or raises FormatterError."""
    for name in ('clang-format-%d' % REQUIRED_MAJOR_VERSION, 'clang-format'):
        path = shutil.which(name)
        if path:
            return path
    raise FormatterError('clang-format %d not found (Debian package clang-format); '
                         'scripts/bootstrap.sh installs it' % REQUIRED_MAJOR_VERSION)


def version(executable):
    """The version string of `executable`, e.g. '14.0.6'."""
    text = subprocess.run([executable, '--version'], check=True, capture_output=True,
                          text=True).stdout
    match = re.search(r'clang-format version (\d+)\.(\d+)\.(\d+)', text)
    if not match:
        raise FormatterError('cannot read the version of %s from %r' % (executable, text))
    return '.'.join(match.groups())


def check(executable, allow_other_version=False):
    """Raises FormatterError unless `executable` is clang-format 14 (or allowed)."""
    found = version(executable)
    if int(found.split('.')[0]) != REQUIRED_MAJOR_VERSION and not allow_other_version:
        raise FormatterError('generated code is formatted with clang-format %d (Debian 12); %s is '
                             'clang-format %s' % (REQUIRED_MAJOR_VERSION, executable, found))
    return found


def format_text(executable, text, filename):
    """`text` laid out by clang-format in the generated code's style."""
    result = subprocess.run([executable, '--style=file:%s' % STYLE, '--assume-filename=%s' % filename],
                            input=text, check=True, capture_output=True, text=True)
    return result.stdout
