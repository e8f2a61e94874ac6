#!/usr/bin/env bash
# A full disk (simulated with a file-size limit, ulimit -f) stops the run with an error that names
# the file and the reason and points to the intact checkpoint; with space again, the run resumes
# and finishes with the same results as an uninterrupted run. An output folder that cannot be
# created is a clear error too.
set -u
bin="$1"; src="$2"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
case="$src/cases/sala/dry.toml"
args=(--quiet --end-time 0.6 --set charge.filling_fraction=0.008 --set contact.dt_fraction=0.15
      --set drive.start_time_s=0 --set drive.ramp_time_s=0.1 --set analysis.settling_time_s=0.2
      --set output.vtk_interval_s=0 --set checkpoint.interval_s=0.05)

"$bin" run "$case" --out "$tmp/whole" "${args[@]}" > /dev/null 2>&1 || fail "uninterrupted run"
# torque_full.csv outgrows 1 MB at about t = 0.2 s, after the first checkpoints.
( ulimit -f 1024; "$bin" run "$case" --out "$tmp/full" "${args[@]}" > /dev/null 2> "$tmp/err" )
rc=$?
[[ $rc -eq 1 ]] || fail "exit code $rc on a full disk (expected 1): $(cat "$tmp/err")"
grep -q "File too large" "$tmp/err" || fail "the reason is not named: $(cat "$tmp/err")"
grep -q "torque_full.csv" "$tmp/err" || fail "the file is not named: $(cat "$tmp/err")"
grep -q -- "--resume" "$tmp/err" || fail "the checkpoint is not pointed to: $(cat "$tmp/err")"
[[ ! -e "$tmp/full/summary.json" ]] || fail "a summary.json was written after the failure"
"$bin" run --resume "$tmp/full" --quiet > /dev/null 2> "$tmp/err2" || fail "resume: $(cat "$tmp/err2")"
/usr/bin/python3 - "$tmp/whole" "$tmp/full" <<'PY' || fail "the resumed run differs"
import json, sys
a, b = (json.load(open(f"{d}/summary.json")) for d in sys.argv[1:])
machine = {"wall_time_s", "ball_steps_per_s", "threads", "restarts", "charge_placement_wall_s"}
assert not [k for k in a if k not in machine and a[k] != b[k]]
for f in ["torque.csv", "torque_full.csv", "energy.csv"]:
    assert open(f"{sys.argv[1]}/{f}", "rb").read() == open(f"{sys.argv[2]}/{f}", "rb").read(), f
PY

"$bin" run "$case" --out /proc/millsim_no_such_place "${args[@]}" > /dev/null 2> "$tmp/err"; rc=$?
[[ $rc -eq 1 ]] && grep -q "cannot create the output folder /proc/millsim_no_such_place" "$tmp/err" ||
  fail "unwritable output folder: rc $rc: $(cat "$tmp/err")"
touch "$tmp/a_file"
"$bin" run "$case" --out "$tmp/a_file" "${args[@]}" > /dev/null 2> "$tmp/err"; rc=$?
[[ $rc -eq 1 ]] && grep -q "a_file" "$tmp/err" || fail "output folder is a file: rc $rc: $(cat "$tmp/err")"
echo "disk full: clear error, intact checkpoint, identical result after resuming"
