#!/usr/bin/python3
"""Regenerates every file under generated/ from the symbolic models.

    /usr/bin/python3 derivation/generate.py --out generated

(or `cmake --build build --target regenerate`).  The output directory is owned by the
generator: files it did not write are removed, so a deleted function leaves no stale
header behind.  Output is deterministic: same models, same SymPy, same bytes.
"""

import argparse
import json
import multiprocessing
import os
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

import sympy  # noqa: E402

REQUIRED_SYMPY = '1.11.1'  # Debian 12's python3-sympy; other versions print other code

MANIFEST = 'manifest.json'


def model_modules():
    """Every derivation model, in the order their files are written."""
    from models import backstepping, helicopter, ins_ekf, kinematics, mettler_r50
    return [helicopter, backstepping, mettler_r50, kinematics, ins_ekf]


def render_model(module):
    """Returns ({relative path: contents}, manifest entry) of one model."""
    from codegen import emit
    started = time.perf_counter()
    model = module.build()
    files, entries = {}, []
    for spec in model.functions:
        text, entry = emit.generate_function(model, spec)
        files[entry['header']] = text
        entries.append(entry)
    files['%s/model_info.h' % model.name] = emit.generate_model_info(model, entries)
    print('  %-12s %d functions, %.1f s' % (model.name, len(entries), time.perf_counter() - started),
          file=sys.stderr)
    return files, {'name': model.name, 'source': model.source, 'description': model.description,
                   'functions': entries}


def _render_by_index(index):
    return render_model(model_modules()[index])


def render_all():
    """Returns {relative path: file contents} for the whole generated tree.

    Models are independent, so they are rendered in parallel processes; the results are
    assembled in the fixed model order, so the output does not depend on scheduling."""
    from codegen import emit
    files = {'common/model_info_types.h': emit.generate_common_types()}
    manifest = {
        'generator': 'derivation/generate.py',
        'sympy': sympy.__version__,
        'regenerate': 'cmake --build build --target regenerate',
        'models': [],
    }
    count = len(model_modules())
    with multiprocessing.get_context('fork').Pool(min(count, os.cpu_count() or 1)) as pool:
        results = pool.map(_render_by_index, range(count))
    for model_files, entry in results:
        files.update(model_files)
        manifest['models'].append(entry)
    files[MANIFEST] = json.dumps(manifest, indent=2, sort_keys=False) + '\n'
    return files


def write_tree(files, out_dir):
    """Writes `files` under out_dir atomically per file and removes stale files."""
    out_dir = os.path.abspath(out_dir)
    if os.path.isdir(out_dir):
        existing = []
        for root, _, names in os.walk(out_dir):
            for name in names:
                existing.append(os.path.relpath(os.path.join(root, name), out_dir))
        if existing and MANIFEST not in existing:
            sys.exit('error: %s is not empty and holds no %s; refusing to overwrite a '
                     'directory the generator does not own' % (out_dir, MANIFEST))
        for rel in sorted(existing):
            if rel not in files:
                os.remove(os.path.join(out_dir, rel))
                print('  removed stale %s' % rel, file=sys.stderr)
    for rel in sorted(files):
        path = os.path.join(out_dir, rel)
        os.makedirs(os.path.dirname(path), exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=os.path.dirname(path), prefix='.tmp-')
        with os.fdopen(fd, 'w', encoding='utf-8', newline='\n') as handle:
            handle.write(files[rel])
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    # Remove directories emptied by stale-file removal.
    for root, dirs, names in os.walk(out_dir, topdown=False):
        if root != out_dir and not dirs and not names:
            os.rmdir(root)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('--out', default=os.path.join(os.path.dirname(HERE), 'generated'),
                        help='output directory (default: generated/ of this checkout)')
    parser.add_argument('--allow-sympy-version', action='store_true',
                        help='run with a SymPy other than %s (output will differ from the '
                             'committed files)' % REQUIRED_SYMPY)
    args = parser.parse_args(argv)
    if sympy.__version__ != REQUIRED_SYMPY and not args.allow_sympy_version:
        sys.exit('error: derivation needs SymPy %s (Debian python3-sympy, run as /usr/bin/python3);'
                 ' this is SymPy %s from %s' % (REQUIRED_SYMPY, sympy.__version__, sys.executable))
    started = time.perf_counter()
    files = render_all()
    write_tree(files, args.out)
    print('generated %d files into %s in %.1f s' % (
        len(files), args.out, time.perf_counter() - started), file=sys.stderr)


if __name__ == '__main__':
    main()
