#!/usr/bin/env python3
"""Edge values in every numeric key of a mission: no input may crash mission-planner.

Copies missions/examples to a scratch folder, then for each mission below and each kind of
numeric key in it (vehicle fields included: the catalogue vehicle is written out inline; the
first primitive or waypoint stands for the others), writes the mission with that value replaced
by each of 0, -1, 1e9, 1000 x and x / 1000, and runs each command below on it. A run passes
when it ends with one of the documented exit codes (0-3: done, outside a limit, input refused,
no solution) within the time limit and, under --json, prints one JSON object holding no NaN or
infinity. Anything else (a crash, a sanitizer report, exit 70, a hang, broken JSON) fails the
run; the mutated mission is kept in <scratch>/failed/ with the command, and the script exits 1.

Usage: python3 tools/run-mutations.py --planner build/tools/mission-planner/mission-planner
                                      [--scratch DIR] [--jobs N] [--timeout-s S] [--only KEY]
Run from anywhere; CI (.ci/run) runs it on the AddressSanitizer + UBSan build."""

import argparse
import copy
import json
import math
import os
import pathlib
import shutil
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor

import yaml

ROOT = pathlib.Path(__file__).resolve().parents[1]

# Commands run on every mutated mission ({out} is a fresh folder per run). Fast ones: the
# mission's checks, two evaluators (corridor and path POF: every descent event) and the
# lattice planner without the NLP.
COMMANDS = [
    ["check", "--json"],
    ["evaluate", "--method", "dla", "--json"],
    ["evaluate", "--method", "pof", "--json"],
    ["plan", "--solver", "none", "--json"],
]


def edge_values(x):
    """The values that replace x: zero, a negative, a huge magnitude, and x scaled both ways."""
    scaled = [x * 1000.0, x / 1000.0] if x else [1e-3, -5.0]
    return [0, -1, 1e9] + scaled


def numeric_leaves(node, path=()):
    if isinstance(node, dict):
        for key, value in node.items():
            yield from numeric_leaves(value, path + (key,))
    elif isinstance(node, list):
        for i, value in enumerate(node):
            yield from numeric_leaves(value, path + (i,))
    elif isinstance(node, (int, float)) and not isinstance(node, bool):
        yield path, node


def kinds_of_leaves(doc, prefixes=None):
    """One numeric leaf per key path with list indices collapsed (the first primitive stands for
    every primitive of its kind), optionally only under the top-level keys `prefixes`."""
    seen = set()
    for path, x in numeric_leaves(doc):
        kind = tuple("*" if isinstance(p, int) else p for p in path)
        if kind in seen or (prefixes and path[0] not in prefixes):
            continue
        seen.add(kind)
        yield path, x


def with_value(doc, path, value):
    out = copy.deepcopy(doc)
    node = out
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = value
    return out


def catalogue_vehicle(name):
    catalogue = yaml.safe_load((ROOT / "missions/data/vehicles.yaml").read_text())
    return next(v for v in catalogue["vehicles"] if v["name"] == name)


def missions():
    """(name, document, top-level keys to mutate or None for all): the coastal town with the
    Talon inline, and with the Phantom 4 inline (a rotorcraft, its routes flown at 10 m/s for
    twice as long; only its vehicle and routes, the rest being the Talon's mission)."""
    coastal = yaml.safe_load((ROOT / "missions/examples/coastal_town.yaml").read_text())
    talon = copy.deepcopy(coastal)
    talon["vehicle"] = catalogue_vehicle("Talon")
    phantom = copy.deepcopy(coastal)
    phantom["vehicle"] = catalogue_vehicle("Phantom 4")
    for t in phantom["trajectories"]:
        if "airspeed_mps" in t:
            t["airspeed_mps"] = 10
        for p in t.get("primitives", []):
            p["airspeed_mps"] = 10
            p["duration_s"] *= 2
    return [("coastal_town_talon", talon, None),
            ("coastal_town_phantom", phantom, {"vehicle", "trajectories"})]


def has_non_finite(value):
    if isinstance(value, float):
        return not math.isfinite(value)
    if isinstance(value, dict):
        return any(has_non_finite(v) for v in value.values())
    if isinstance(value, list):
        return any(has_non_finite(v) for v in value)
    return False


def problem_of(command, done):
    """Why a finished run fails, or None when it passes."""
    if done.returncode not in (0, 1, 2, 3):
        return f"exit code {done.returncode}"
    if "--json" in command:
        try:
            parsed = json.loads(done.stdout)  # NaN and Infinity parse, as floats
        except json.JSONDecodeError as e:
            return f"stdout is not one JSON object ({e})"
        if has_non_finite(parsed):
            return "NaN or infinity in the JSON"
    return None


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--planner", required=True, help="the mission-planner binary")
    parser.add_argument("--scratch", help="scratch folder (default: a new temporary one)")
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    parser.add_argument("--only", help="mutate only the keys whose dotted path contains this "
                                       "text (e.g. vehicle.mass_kg), to repeat a failure")
    parser.add_argument("--timeout-s", type=float, default=120.0,
                        help="longest run allowed [s]; the slowest passing run under ASan "
                             "takes a few seconds")
    args = parser.parse_args()
    planner = str(pathlib.Path(args.planner).resolve())
    scratch = pathlib.Path(args.scratch or tempfile.mkdtemp(prefix="riskplan-mutations-"))
    examples = scratch / "examples"  # the missions' layer files, found beside them
    shutil.rmtree(examples, ignore_errors=True)
    shutil.copytree(ROOT / "missions/examples", examples)
    failed_dir = scratch / "failed"
    shutil.rmtree(failed_dir, ignore_errors=True)

    jobs = []
    for name, doc, prefixes in missions():
        for path, x in kinds_of_leaves(doc, prefixes):
            if args.only and args.only not in ".".join(map(str, path)):
                continue
            for value in edge_values(x):
                jobs.append((name, doc, path, value))

    def run(index):
        name, doc, path, value = jobs[index]
        mission = examples / f"mutation_{index}.yaml"
        mission.write_text(yaml.safe_dump(with_value(doc, path, value)))
        key = ".".join(map(str, path))
        failures, codes = [], []
        for command in COMMANDS:
            full = [planner, command[0], str(mission)] + command[1:]
            try:
                done = subprocess.run(full, capture_output=True, text=True,
                                      timeout=args.timeout_s, cwd=scratch)
                problem = problem_of(command, done)
                codes.append(done.returncode)
                tail = done.stderr[-600:]
            except subprocess.TimeoutExpired:
                problem, tail = f"no result within {args.timeout_s} s", ""
                codes.append("timeout")
            if problem:
                failures.append(f"{name}: {key} = {value!r}: `mission-planner "
                                f"{' '.join(command)}`: {problem}\n    {tail.strip()}")
        if failures:
            failed_dir.mkdir(exist_ok=True)
            shutil.copy(mission, failed_dir / f"{name}_{index}.yaml")
        mission.unlink()
        return failures, codes

    start = time.monotonic()
    failures, counts = [], {}
    with ThreadPoolExecutor(max(1, args.jobs)) as pool:
        for found, codes in pool.map(run, range(len(jobs))):
            failures += found
            for c in codes:
                counts[c] = counts.get(c, 0) + 1
    seconds = time.monotonic() - start
    summary = ", ".join(f"exit {c}: {n}" for c, n in sorted(counts.items(), key=str))
    print(f"mutations: {len(jobs)} missions x {len(COMMANDS)} commands in {seconds:.0f} s "
          f"({summary})")
    for f in failures:
        print("FAIL " + f)
    if failures:
        print(f"mutations: {len(failures)} runs failed; their missions are in {failed_dir}")
        return 1
    if not args.scratch:
        shutil.rmtree(scratch)
    return 0


if __name__ == "__main__":
    sys.exit(main())
