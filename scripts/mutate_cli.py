#!/usr/bin/python3
"""Mutation run of the `heli` command line's input readers.

Each surface is a command reading one file; the file is mutated many times (bytes flipped,
cut, repeated; numbers replaced by extreme values; YAML aliases, deep nesting, NUL escapes;
JSON duplicate keys) and the command is run on every mutant.  Counted per surface:

  crash     a signal, or an exit status other than 0..4
  hang      no end within --timeout seconds
  exit4     exit status 4 (an unexpected error)
  memory    peak resident memory above 2 GB
  bad_ok    exit 0 on a mutant that is invalid by construction
  no_name   exit 2 whose message does not name the mutated file
  overwrote an input file changed (the outputs are pointed at inputs on purpose too)
  leftover  an output file present after a non-zero exit

    /usr/bin/python3 scripts/mutate_cli.py --heli build/bin/heli --mutants 30
"""

import argparse
import hashlib
import json
import os
import random
import re
import resource
import shutil
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SHARED = os.path.join(os.path.dirname(ROOT), "shared", "data")
LIMIT_BYTES = 2 << 30

NUMBERS = ["1e308", "-1e308", "nan", ".inf", "-1", "0", "1e-320", "99999999999", "1e30", "-0", "4294967296"]


def sha(path):
    if not os.path.isfile(path):
        return None
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def mutate_text(text, rng, kind):
    """A random mutant of a text file; returns (mutant, invalid_by_construction)."""
    lines = text.split("\n")
    op = rng.randrange(9)
    if op == 0 and text:  # flip bytes
        data = bytearray(text.encode("utf-8", "surrogateescape"))
        for _ in range(rng.randint(1, 4)):
            data[rng.randrange(len(data))] = rng.randrange(256)
        return data.decode("utf-8", "surrogateescape"), False
    if op == 1:  # cut
        return text[: rng.randrange(len(text) + 1)], False
    if op == 2:  # repeat a line (a duplicate key, mostly)
        i = rng.randrange(len(lines))
        lines.insert(i, lines[i])
        return "\n".join(lines), False
    numbers = list(re.finditer(r"(?<![\w.])-?\d+(\.\d+)?([eE][-+]?\d+)?(?![\w.])", text))
    if op in (3, 4) and numbers:  # an extreme number
        m = rng.choice(numbers)
        value = rng.choice(NUMBERS)
        if kind == "json" and value in ("nan", ".inf"):
            value = "1e400"
        return text[: m.start()] + value + text[m.end():], False
    if op == 5 and numbers:  # a NUL inside a value
        m = rng.choice(numbers)
        if kind == "json":
            return text[: m.start()] + '"' + m.group(0) + '\\u0000"' + text[m.end():], True
        return text[: m.start()] + '"' + m.group(0) + '\\0e-5"' + text[m.end():], True
    if op == 6:  # deep nesting
        depth = rng.choice([200, 5000, 100000])
        nest = "[" * depth + "1" + "]" * depth
        if kind == "json":
            return text.replace("{", '{"deep": ' + nest + ", ", 1), True
        return text + "\ndeep_nesting_key: " + nest + "\n", True
    if op == 7 and kind == "yaml":  # billion laughs
        bomb = ['a0: &a0 ["lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol"]']
        for k in range(1, 10):
            bomb.append("a%d: &a%d [%s]" % (k, k, ", ".join(["*a%d" % (k - 1)] * 9)))
        return "\n".join(bomb) + "\n" + text, True
    if op == 7 and kind == "json":  # a key given twice
        m = re.search(r'"(\w+)":\s*("[^"]*"|[-\d.eE+]+)', text)
        if m:
            return text[: m.start()] + m.group(0) + ", " + m.group(0) + text[m.end():], True
    # insert random bytes
    data = bytearray(text.encode("utf-8", "surrogateescape"))
    i = rng.randrange(len(data) + 1)
    data[i:i] = bytes(rng.randrange(256) for _ in range(rng.randint(1, 16)))
    return data.decode("utf-8", "surrogateescape"), False


def mutate_binary(data, rng):
    data = bytearray(data)
    op = rng.randrange(4)
    if op == 0:
        for _ in range(rng.randint(1, 8)):
            data[rng.randrange(len(data))] = rng.randrange(256)
    elif op == 1:
        del data[rng.randrange(len(data)):]
    elif op == 2:  # a 32-bit field set to a large value
        i = rng.randrange(max(1, len(data) - 4))
        data[i:i + 4] = rng.choice([b"\xff\xff\xff\x7f", b"\x00\x00\x00\x80", b"\xff\xff\xff\xff"])
    else:
        i = rng.randrange(len(data))
        j = min(len(data), i + rng.randint(1, 4096))
        data[i:i] = data[i:j]
    return bytes(data), False


class Surface:
    """A command on a work directory; `target` is the file mutated, `inputs` all files it reads."""

    def __init__(self, name, setup, command, target, kind, inputs, outputs):
        self.name, self.setup, self.command = name, setup, command
        self.target, self.kind, self.inputs, self.outputs = target, kind, inputs, outputs


def copy_scenario_tree(work):
    shutil.copytree(os.path.join(ROOT, "scenarios"), os.path.join(work, "scenarios"))
    shutil.copytree(os.path.join(ROOT, "params"), os.path.join(work, "params"))
    # The realistic scenario names its presets by file, so that it reads the copies.
    path = os.path.join(work, "scenarios", "simulation_1_realistic.yaml")
    with open(path) as f:
        text = f.read()
    text = text.replace("preset: typical_digital_servo", "preset: ../params/actuators/typical_digital_servo.yaml")
    text = text.replace("preset: typical_small_helicopter", "file: ../params/sensors/typical_small_helicopter.yaml")
    with open(path, "w") as f:
        f.write(text)


def head_csv(work, lines=2500):
    with open(os.path.join(SHARED, "trex550_hover.csv")) as f, open(os.path.join(work, "log.csv"), "w") as g:
        for k, line in enumerate(f):
            if k >= lines:
                break
            g.write(line)


def setup_sim_log(heli):
    def setup(work):
        copy_scenario_tree(work)
        run([heli, "sim", "scenarios/sysid_hover_sweeps.yaml", "--log", "sim.csv"], work, 120)
        run([heli, "freq-response", "sim.csv", "--mapping", os.path.join(ROOT, "identification/mappings/heli_sim_log.yaml"),
             "--inputs", "delta_lat", "--outputs", "roll_rate", "--json", "fr.json"], work, 120)
    return setup


def surfaces(heli):
    maps = os.path.join(ROOT, "identification", "mappings")
    short = ["--set", "duration_s=2"]
    return [
        Surface("scenario", copy_scenario_tree, ["sim", "scenarios/hover.yaml", "--summary", "out.json", "--log", "out.csv"] + short,
                "scenarios/hover.yaml", "yaml", ["scenarios/hover.yaml", "scenarios/gains/pid.yaml"], ["out.json", "out.csv"]),
        Surface("gains", copy_scenario_tree, ["sim", "scenarios/hover.yaml", "--summary", "out.json"] + short,
                "scenarios/gains/pid.yaml", "yaml", ["scenarios/hover.yaml", "scenarios/gains/pid.yaml"], ["out.json"]),
        Surface("sensor_preset", copy_scenario_tree,
                ["sim", "scenarios/simulation_1_realistic.yaml", "--summary", "out.json", "--set", "duration_s=6"],
                "params/sensors/typical_small_helicopter.yaml", "yaml",
                ["params/sensors/typical_small_helicopter.yaml"], ["out.json"]),
        Surface("actuator_preset", copy_scenario_tree,
                ["sim", "scenarios/simulation_1_realistic.yaml", "--summary", "out.json", "--set", "duration_s=6"],
                "params/actuators/typical_digital_servo.yaml", "yaml",
                ["params/actuators/typical_digital_servo.yaml"], ["out.json"]),
        Surface("parameter_set", copy_scenario_tree, ["sim", "scenarios/hover.yaml", "--params", "params/xcell60.yaml",
                                                      "--summary", "out.json"] + short,
                "params/xcell60.yaml", "yaml", ["params/xcell60.yaml"], ["out.json"]),
        Surface("excitation", copy_scenario_tree, ["excitation", "scenarios/sysid_hover_multisine.yaml", "--out", "out.csv"],
                "scenarios/sysid_hover_multisine.yaml", "yaml", ["scenarios/sysid_hover_multisine.yaml"], ["out.csv"]),
        Surface("campaign", lambda w: (copy_scenario_tree(w), shutil.copytree(os.path.join(ROOT, "campaigns"),
                                                                               os.path.join(w, "campaigns"))),
                ["campaign", "campaigns/robustness_simulation_1.yaml", "--samples", "2", "--no-figures", "--out", "cout",
                 "--set", "duration_s=2"],
                "campaigns/robustness_simulation_1.yaml", "yaml", ["campaigns/robustness_simulation_1.yaml"],
                ["cout/campaign.json", "cout/runs.partial.csv", "cout/runs.csv", "cout/summary.json"]),
        Surface("mapping", lambda w: (head_csv(w), shutil.copy(os.path.join(maps, "trex550_hover_csv.yaml"), w)),
                ["check-log", "log.csv", "--mapping", "trex550_hover_csv.yaml", "--json", "out.json"],
                "trex550_hover_csv.yaml", "yaml", ["log.csv", "trex550_hover_csv.yaml"], ["out.json"]),
        Surface("csv_log", head_csv, ["check-log", "log.csv", "--mapping", os.path.join(maps, "trex550_hover_csv.yaml"),
                                      "--json", "out.json"],
                "log.csv", "text", ["log.csv"], ["out.json"]),
        Surface("mat_log", lambda w: shutil.copy(os.path.join(SHARED, "trex550_hover.mat"), os.path.join(w, "log.mat")),
                ["check-log", "log.mat", "--mapping", os.path.join(maps, "trex550_hover_mat.yaml"), "--json", "out.json"],
                "log.mat", "binary", ["log.mat"], ["out.json"]),
        Surface("ulog", lambda w: shutil.copy(os.path.join(SHARED, "px4", "sample_log_small.ulg"), os.path.join(w, "log.ulg")),
                ["log-info", "log.ulg", "--json", "out.json"], "log.ulg", "binary", ["log.ulg"], ["out.json"]),
        Surface("freq_response", setup_sim_log(heli),
                ["freq-fit", "fr.json", "--model", "mettler_r50", "--params", "l_b,tau_f", "--pairs", "delta_lat/roll_rate",
                 "--json", "out.json"],
                "fr.json", "json", ["fr.json"], ["out.json"]),
    ]


def run(argv, cwd, timeout):
    """(status or None on timeout, stderr, peak rss bytes)."""
    start = time.time()
    proc = subprocess.Popen(argv, cwd=cwd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                            env=dict(os.environ, HELI_DATA_DIR=ROOT))
    try:
        _, err = proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.communicate()
        return None, "", 0
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    del start
    return proc.returncode, err.decode("utf-8", "replace"), usage.ru_maxrss * 1024


def path_mutants(surface):
    """Outputs pointed at inputs: as written, through ./, through a symlink; an input a directory."""
    out = []
    for inp in surface.inputs:
        for out_file in surface.outputs[:1]:
            if "/" in out_file:
                continue
            for spelled in (inp, "./" + inp, "link_to_input"):
                cmd = [spelled if a == out_file else a for a in surface.command]
                out.append(("output=" + spelled, cmd, spelled == "link_to_input" and inp))
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--heli", required=True)
    parser.add_argument("--mutants", type=int, default=30)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--timeout", type=float, default=60)
    parser.add_argument("--only", default="")
    parser.add_argument("--keep", default="", help="directory for the mutants that were findings")
    args = parser.parse_args()
    heli = os.path.abspath(args.heli)
    totals = {}
    findings = []
    for surface in surfaces(heli):
        if args.only and surface.name not in args.only.split(","):
            continue
        base = tempfile.mkdtemp(prefix="heli_mutate_")
        pristine = os.path.join(base, "pristine")
        os.makedirs(pristine)
        surface.setup(pristine)
        counts = dict(runs=0, crash=0, hang=0, exit4=0, memory=0, bad_ok=0, no_name=0, overwrote=0, leftover=0)
        rng = random.Random("%s-%d" % (surface.name, args.seed))
        with open(os.path.join(pristine, surface.target), "rb") as f:
            original = f.read()
        cases = []
        for k in range(args.mutants):
            if surface.kind == "binary":
                data, bad = mutate_binary(original, rng)
            else:
                text, bad = mutate_text(original.decode("utf-8", "surrogateescape"), rng, surface.kind)
                data = text.encode("utf-8", "surrogateescape")
            cases.append(("mutant%d" % k, surface.command, data, bad, None))
        for label, cmd, link in path_mutants(surface):
            cases.append((label, cmd, original, True, link))
        cases.append(("input=directory", surface.command, None, True, None))
        for label, cmd, data, bad, link in cases:
            work = os.path.join(base, "w")
            shutil.rmtree(work, ignore_errors=True)
            shutil.copytree(pristine, work, symlinks=True)
            target = os.path.join(work, surface.target)
            if data is None:  # the input is a directory
                os.remove(target)
                os.makedirs(target)
            else:
                with open(target, "wb") as f:
                    f.write(data)
            if link:
                os.symlink(link, os.path.join(work, "link_to_input"))
            before = {p: sha(os.path.join(work, p)) for p in surface.inputs}
            # The peak memory of one child: run each through a fresh helper process.
            status, err, rss = run_isolated([heli] + cmd, work, args.timeout)
            counts["runs"] += 1
            finding = []
            if status is None:
                finding.append("hang")
            elif status < 0 or status > 4:
                finding.append("crash")
            elif status == 4:
                finding.append("exit4")
            if rss > LIMIT_BYTES:
                finding.append("memory")
            if bad and status == 0:
                finding.append("bad_ok")
            if status == 2 and os.path.basename(surface.target) not in err and "input=" not in label \
                    and "output=" not in label:
                finding.append("no_name")
            if any(sha(os.path.join(work, p)) != before[p] for p in surface.inputs):
                finding.append("overwrote")
            if status not in (0, None) and any(os.path.exists(os.path.join(work, o)) for o in surface.outputs):
                finding.append("leftover")
            for f in finding:
                counts[f] += 1
            if finding:
                findings.append((surface.name, label, finding, status, err.strip().splitlines()[-1:] if err else []))
                if args.keep:
                    os.makedirs(args.keep, exist_ok=True)
                    with open(os.path.join(args.keep, "%s-%s" % (surface.name, label.replace("/", "_"))), "wb") as f:
                        f.write(data or b"")
        shutil.rmtree(base, ignore_errors=True)
        totals[surface.name] = counts
        print(surface.name, json.dumps(counts), flush=True)
    for f in findings:
        print("finding:", f)
    keys = ["runs", "crash", "hang", "exit4", "memory", "bad_ok", "no_name", "overwrote", "leftover"]
    print("total", json.dumps({k: sum(c[k] for c in totals.values()) for k in keys}))


def run_isolated(argv, cwd, timeout):
    """Runs argv under a helper so that RUSAGE_CHILDREN is this one run's peak."""
    helper = ("import resource,subprocess,sys,json\n"
              "try:\n"
              "  p=subprocess.run(sys.argv[2:],stdout=subprocess.DEVNULL,stderr=subprocess.PIPE,timeout=float(sys.argv[1]))\n"
              "  s=p.returncode; e=p.stderr.decode('utf-8','replace')\n"
              "except subprocess.TimeoutExpired:\n"
              "  s=None; e=''\n"
              "r=resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss*1024\n"
              "sys.stdout.write(json.dumps([s,e[-4000:],r]))\n")
    proc = subprocess.run([sys.executable, "-c", helper, str(timeout)] + argv, cwd=cwd, capture_output=True,
                          env=dict(os.environ, HELI_DATA_DIR=ROOT))
    try:
        status, err, rss = json.loads(proc.stdout.decode())
    except ValueError:
        return -99, proc.stderr.decode("utf-8", "replace"), 0
    return status, err, rss


if __name__ == "__main__":
    main()
