#!/usr/bin/env python3
"""Compares two run folders of millsim: every output file byte for byte, summary.json key by key.

Usage: compare_runs.py [--other-scenario] REFERENCE_DIR RUN_DIR
The reference folder holds summary.json, the small output files, and large.sha256: the SHA-256 of
every VTK file and of every output file larger than LARGE_BYTES (too large to keep). Keys that measure the machine rather than the physics
(timings, throughputs, thread counts) are not compared. --other-scenario: the run's scenario is meant to differ from the reference's in its text only
(a key added with the old behaviour as a setting): scenario.toml and scenario_hash are not compared.
Exit code 0 when equal, 1 otherwise.
"""
import hashlib
import json
import os
import sys

# Results of the machine, not of the simulation.
TIMING_KEYS = {"wall_time_s", "threads", "time_split_s", "ball_steps_per_s",
               "element_steps_per_s", "pulp_particle_steps_per_s",
               "charge_placement_wall_s"}
# Files written by the run that depend on the wall clock, or are not results.
SKIP_FILES = {"stdout.txt", "stderr.txt"}
LARGE_BYTES = 256 * 1024


def skipped(name):
    """Checkpoints (of every rank) hold the wall-clock time; the logs are not results."""
    return name in SKIP_FILES or name.startswith("checkpoint")


def large_files(run_dir):
    """The run's files kept as hashes: every VTK file and every other file over LARGE_BYTES."""
    names = [n for n in sorted(os.listdir(run_dir))
             if not skipped(n) and os.path.isfile(os.path.join(run_dir, n))
             and os.path.getsize(os.path.join(run_dir, n)) > LARGE_BYTES]
    vtk = os.path.join(run_dir, "vtk")
    names += [f"vtk/{n}" for n in sorted(os.listdir(vtk))] if os.path.isdir(vtk) else []
    return names


def large_hashes(run_dir):
    """SHA-256 of large_files(), as 'hash  name' lines."""
    lines = []
    for name in large_files(run_dir):
        with open(os.path.join(run_dir, name), "rb") as f:
            lines.append(f"{hashlib.sha256(f.read()).hexdigest()}  {name}")
    return "\n".join(lines) + "\n"


SCENARIO_FILES = {"scenario.toml"}
SCENARIO_KEYS = {"scenario_hash"}


def summary_differences(a, b, path="", ignore=frozenset()):
    """The keys where two summaries differ, timings (and `ignore`) left out."""
    out = []
    for k in sorted(set(a) | set(b)):
        if k in TIMING_KEYS or k in ignore:
            continue
        where = f"{path}{k}"
        if k not in a or k not in b:
            out.append(f"{where}: only in {'run' if k not in a else 'reference'}")
        elif isinstance(a[k], dict) and isinstance(b[k], dict):
            out.extend(summary_differences(a[k], b[k], where + ".", ignore))
        elif a[k] != b[k] and not (a[k] != a[k] and b[k] != b[k]):  # NaN equals NaN here
            out.append(f"{where}: reference {a[k]!r}, run {b[k]!r}")
    return out


def compare(ref_dir, run_dir, other_scenario=False):
    problems = []
    for name in sorted(os.listdir(ref_dir)):
        if skipped(name) or (other_scenario and name in SCENARIO_FILES):
            continue
        ref_path = os.path.join(ref_dir, name)
        if name == "large.sha256":
            want = dict(reversed(line.split("  ", 1)) for line in open(ref_path).read().split("\n") if line)
            have = dict(reversed(line.split("  ", 1)) for line in large_hashes(run_dir).split("\n") if line)
            for f in sorted(set(want) | set(have)):
                if want.get(f) != have.get(f):
                    problems.append(f"{f}: differs (large.sha256)")
            continue
        run_path = os.path.join(run_dir, name)
        if not os.path.exists(run_path):
            problems.append(f"{name}: missing")
        elif name == "summary.json":
            with open(ref_path) as fa, open(run_path) as fb:
                problems.extend(summary_differences(json.load(fa), json.load(fb),
                                                    ignore=SCENARIO_KEYS if other_scenario else frozenset()))
        elif open(ref_path, "rb").read() != open(run_path, "rb").read():
            problems.append(f"{name}: differs")
    for name in sorted(os.listdir(run_dir)):
        if not skipped(name) and name != "vtk" and not name.startswith(".") and \
                name not in large_files(run_dir) and not os.path.exists(os.path.join(ref_dir, name)):
            problems.append(f"{name}: new file, not in the reference")
    return problems


def main():
    args = sys.argv[1:]
    other_scenario = "--other-scenario" in args
    args = [a for a in args if a != "--other-scenario"]
    if len(args) != 2:
        print(__doc__)
        return 2
    problems = compare(args[0], args[1], other_scenario)
    for p in problems:
        print(f"  {p}")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
