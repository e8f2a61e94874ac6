#!/usr/bin/env python3
"""Compares two run folders of millsim: every output file byte for byte, summary.json key by key.

Usage: compare_runs.py REFERENCE_DIR RUN_DIR
The reference folder holds summary.json, the small output files, and large.sha256: the SHA-256 of
every VTK file and of every output file larger than LARGE_BYTES (too large to keep). Keys that measure the machine rather than the physics
(timings, throughputs, thread counts) are not compared. Exit code 0 when equal, 1 otherwise.
"""
import hashlib
import json
import os
import sys

# Results of the machine, not of the simulation.
TIMING_KEYS = {"wall_time_s", "threads", "time_split_s", "ball_steps_per_s",
               "element_steps_per_s", "pulp_particle_steps_per_s"}
# Files written by the run that depend on the wall clock, or are not results.
SKIP_FILES = {"checkpoint.bin", "checkpoint.prev.bin", "stdout.txt", "stderr.txt"}
LARGE_BYTES = 256 * 1024


def large_files(run_dir):
    """The run's files kept as hashes: every VTK file and every other file over LARGE_BYTES."""
    names = [n for n in sorted(os.listdir(run_dir))
             if n not in SKIP_FILES and os.path.isfile(os.path.join(run_dir, n))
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


def summary_differences(a, b, path=""):
    """The keys where two summaries differ, timings left out."""
    out = []
    for k in sorted(set(a) | set(b)):
        if k in TIMING_KEYS:
            continue
        where = f"{path}{k}"
        if k not in a or k not in b:
            out.append(f"{where}: only in {'run' if k not in a else 'reference'}")
        elif isinstance(a[k], dict) and isinstance(b[k], dict):
            out.extend(summary_differences(a[k], b[k], where + "."))
        elif a[k] != b[k] and not (a[k] != a[k] and b[k] != b[k]):  # NaN equals NaN here
            out.append(f"{where}: reference {a[k]!r}, run {b[k]!r}")
    return out


def compare(ref_dir, run_dir):
    problems = []
    for name in sorted(os.listdir(ref_dir)):
        if name in SKIP_FILES:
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
                problems.extend(summary_differences(json.load(fa), json.load(fb)))
        elif open(ref_path, "rb").read() != open(run_path, "rb").read():
            problems.append(f"{name}: differs")
    for name in sorted(os.listdir(run_dir)):
        if name not in SKIP_FILES and name != "vtk" and not name.startswith(".") and \
                name not in large_files(run_dir) and not os.path.exists(os.path.join(ref_dir, name)):
            problems.append(f"{name}: new file, not in the reference")
    return problems


def main():
    if len(sys.argv) != 3:
        print(__doc__)
        return 2
    problems = compare(sys.argv[1], sys.argv[2])
    for p in problems:
        print(f"  {p}")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
