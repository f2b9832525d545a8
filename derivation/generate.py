#!/usr/bin/python3
"""Regenerates every file under generated/ from the symbolic models.

    /usr/bin/python3 derivation/generate.py --out generated

(or `cmake --build build --target regenerate`).  The output directory is owned by the
generator: files it did not write are removed, so a deleted function leaves no stale
header behind.  Output is deterministic: same models, same SymPy, same clang-format,
same bytes.

Work runs in parallel at two levels: one process per model derives it, then forks one
worker per function (up to --jobs at a time) that inherit the derived expressions and
plan, print, render and format that function.  Results are assembled in a fixed order,
so the output does not depend on scheduling.
"""

import argparse
import json
import multiprocessing
import os
import sys
import tempfile
import queue as queue_module
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

# SymPy's cache of constructed expressions (1000 entries by default) is far smaller than
# the derivation's working set; unbounded, repeated constructions are found again.  It is
# read when SymPy is first imported.
os.environ.setdefault('SYMPY_CACHE_SIZE', 'None')

import sympy  # noqa: E402

from codegen import emit, formatter, sympy_speedups  # noqa: E402

REQUIRED_SYMPY = '1.11.1'  # Debian 12's python3-sympy; other versions print other code

MANIFEST = 'manifest.json'
SOURCES = 'sources.cmake'
FORK = multiprocessing.get_context('fork')


def model_modules():
    """Every derivation model, in the order their files are written."""
    from models import backstepping, frames, helicopter, ins_ekf, kinematics, mettler_r50
    return [helicopter, backstepping, mettler_r50, kinematics, frames, ins_ekf]


# The model a function worker inherits from its model process (fork), so that the
# derived expressions are not pickled.
_MODEL = None


def _render_function(generator, index):
    files, entry = emit.generate_function(_MODEL, _MODEL.functions[index])
    return generator.format(files), entry


class Generator:
    """Runs the models with one clang-format and a number of parallel jobs."""

    def __init__(self, clang_format, jobs):
        self.clang_format = clang_format
        self.jobs = max(1, jobs)

    def format(self, files):
        return {rel: formatter.format_text(self.clang_format, text, rel) if rel.endswith(('.h', '.cc'))
                else text for rel, text in files.items()}

    def render_model(self, module):
        """Returns ({relative path: contents}, manifest entry) of one model."""
        global _MODEL
        started = time.perf_counter()
        sympy_speedups.install()
        _MODEL = model = module.build()
        count = len(model.functions)
        with FORK.Pool(min(self.jobs, count)) as pool:
            results = pool.starmap(_render_function, [(self, i) for i in range(count)], chunksize=1)
        files, entries = {}, []
        for function_files, entry in results:
            files.update(function_files)
            entries.append(entry)
        files.update(self.format({'%s/model_info.h' % model.name: emit.generate_model_info(model, entries)}))
        print('  %-12s %d functions, %.1f s' % (model.name, count, time.perf_counter() - started),
              file=sys.stderr)
        return files, emit.model_entry(model, entries)

    def _model_process(self, index, queue):
        queue.put((index, self.render_model(model_modules()[index])))

    def render_all(self):
        """Returns {relative path: file contents} for the whole generated tree."""
        files = self.format({'common/model_info_types.h': emit.generate_common_types()})
        manifest = {
            'generator': 'derivation/generate.py',
            'sympy': sympy.__version__,
            'clang_format': str(formatter.REQUIRED_MAJOR_VERSION),
            'regenerate': 'cmake --build build --target regenerate',
            'models': [],
        }
        count = len(model_modules())
        queue = FORK.Queue()
        processes = [FORK.Process(target=self._model_process, args=(i, queue)) for i in range(count)]
        for p in processes:
            p.start()
        results = {}
        while len(results) < count:
            try:
                index, result = queue.get(timeout=1.0)
                results[index] = result
            except queue_module.Empty:
                # A model process that died cannot put its result: stop instead of waiting.
                failed = [p for p in processes if p.exitcode not in (None, 0)]
                if failed:
                    for p in processes:
                        p.terminate()
                    sys.exit('error: a model process failed (exit code %s)' % failed[0].exitcode)
        for p in processes:
            p.join()
            if p.exitcode != 0:
                sys.exit('error: a model process failed (exit code %s)' % p.exitcode)
        for i in range(count):
            model_files, entry = results[i]
            files.update(model_files)
            manifest['models'].append(entry)
        files[SOURCES] = emit.generate_sources_list(
            [f['source'] for m in manifest['models'] for f in m['functions'] if 'source' in f])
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
    parser.add_argument('--jobs', type=int, default=os.cpu_count() or 1,
                        help='functions rendered at the same time per model (default: CPUs)')
    parser.add_argument('--allow-sympy-version', action='store_true',
                        help='run with a SymPy other than %s (output will differ from the '
                             'committed files)' % REQUIRED_SYMPY)
    parser.add_argument('--allow-clang-format-version', action='store_true',
                        help='format with a clang-format other than %d (output may differ from '
                             'the committed files)' % formatter.REQUIRED_MAJOR_VERSION)
    args = parser.parse_args(argv)
    if sympy.__version__ != REQUIRED_SYMPY and not args.allow_sympy_version:
        sys.exit('error: derivation needs SymPy %s (Debian python3-sympy, run as /usr/bin/python3);'
                 ' this is SymPy %s from %s' % (REQUIRED_SYMPY, sympy.__version__, sys.executable))
    try:
        clang_format = formatter.find_clang_format()
        formatter.check(clang_format, args.allow_clang_format_version)
    except formatter.FormatterError as error:
        sys.exit('error: %s' % error)
    started = time.perf_counter()
    files = Generator(clang_format, args.jobs).render_all()
    write_tree(files, args.out)
    print('generated %d files into %s in %.1f s' % (
        len(files), args.out, time.perf_counter() - started), file=sys.stderr)


if __name__ == '__main__':
    main()
