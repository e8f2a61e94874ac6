#!/usr/bin/env bash
# Ctrl-C (SIGINT) stops a run cleanly: exit code 130, every file complete, summary marked incomplete.
set -u
bin="$1"; src="$2"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
"$bin" run "$src/cases/sala/dry.toml" --out "$tmp/run" --quiet --end-time 100 \
  --set charge.filling_fraction=0.05 --set contact.dt_fraction=0.1 > "$tmp/stdout" 2> "$tmp/stderr" &
pid=$!
sleep 3
kill -INT $pid
wait $pid; rc=$?
[[ $rc -eq 130 ]] || fail "exit code $rc after SIGINT (expected 130): $(cat "$tmp/stderr")"
/usr/bin/python3 - "$tmp/run" <<'PY' || fail "outputs after interruption"
import json, os, sys, csv
run = sys.argv[1]
s = json.load(open(os.path.join(run, "summary.json")))
assert s["completed"] is False
assert 0 < s["end_time_s"] < 100
for name in ["torque_full.csv", "energy.csv"]:
    rows = list(csv.reader(open(os.path.join(run, name))))
    assert len(rows) > 1, name
    assert all(len(r) == len(rows[0]) for r in rows), f"{name}: a cut row"
    float(rows[-1][0])
assert len(list(open(os.path.join(run, "torque_by_angle.csv")))) == 181
PY
echo "interrupt: clean stop, consistent files"
