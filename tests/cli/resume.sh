#!/usr/bin/env bash
# Checkpoint and restart through the command line: a run killed at a random moment (SIGKILL) and
# resumed with `millsim run --resume`, and one stopped with SIGTERM and resumed, give the same
# summary.json results and byte-identical output files as the same run done in one go.
set -u
bin="$1"; src="$2"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
# 36 balls, one revolution averaged after 0.2 s; a checkpoint every 0.05 s of simulated time.
args=(--quiet --set charge.filling_fraction=0.008 --set contact.dt_fraction=0.15
      --set drive.start_time_s=0 --set drive.ramp_time_s=0.1 --set analysis.settling_time_s=0.2
      --set output.vtk_interval_s=0.1 --set checkpoint.interval_s=0.05)
case="$src/cases/sala/dry.toml"

"$bin" run "$case" --out "$tmp/whole" "${args[@]}" --end-time 1.3 > /dev/null 2> "$tmp/whole.err" ||
  fail "uninterrupted run: $(cat "$tmp/whole.err")"

same() {  # same results and files as the uninterrupted run
  /usr/bin/python3 - "$tmp/whole" "$1" <<'PY' || fail "$1 differs from the uninterrupted run"
import json, sys, os
a, b = sys.argv[1], sys.argv[2]
sa, sb = json.load(open(f"{a}/summary.json")), json.load(open(f"{b}/summary.json"))
machine = {"wall_time_s", "ball_steps_per_s", "threads", "restarts", "charge_placement_wall_s"}
diff = [k for k in sa if k not in machine and sa[k] != sb.get(k)]
assert not diff, f"summary keys differ: {diff}"
assert sb["completed"] is True and sb["restarts"] >= 1 and sa["torque_valid"] is True
for f in ["torque.csv", "torque_full.csv", "energy.csv", "torque_by_angle.csv", "series.pvd",
          "vtk/balls_000012.vtp"]:
    assert open(f"{a}/{f}", "rb").read() == open(f"{b}/{f}", "rb").read(), f
PY
}

# SIGKILL at a random moment after the first checkpoint: no chance to clean up.
"$bin" run "$case" --out "$tmp/killed" "${args[@]}" --end-time 1.3 > /dev/null 2>&1 &
pid=$!
for _ in $(seq 600); do [[ -f "$tmp/killed/checkpoint.bin" ]] && break; sleep 0.05; done
[[ -f "$tmp/killed/checkpoint.bin" ]] || fail "no checkpoint was written"
delay=$(awk -v r=$RANDOM 'BEGIN { printf "%.2f", r / 32767 }')
echo "killing after a further ${delay} s"
sleep "$delay"
kill -KILL $pid 2>/dev/null
wait $pid 2>/dev/null
[[ ! -f "$tmp/killed/summary.json" ]] || fail "the run had finished before it was killed"
"$bin" run --resume "$tmp/killed" --quiet > /dev/null 2> "$tmp/resume.err" ||
  fail "resume after SIGKILL: $(cat "$tmp/resume.err")"
same "$tmp/killed"

# SIGTERM: a clean stop (exit 130, a closing checkpoint, summary marked incomplete), then resumed
# in two parts, the second on two threads.
"$bin" run "$case" --out "$tmp/term" "${args[@]}" --end-time 0.7 > /dev/null 2>&1 &
pid=$!
for _ in $(seq 600); do [[ -f "$tmp/term/checkpoint.bin" ]] && break; sleep 0.05; done
sleep 0.3
kill -TERM $pid
wait $pid; rc=$?
[[ $rc -eq 130 ]] || fail "exit code $rc after SIGTERM (expected 130)"
/usr/bin/python3 -c "import json,sys; s=json.load(open(sys.argv[1])); assert s['completed'] is False" \
  "$tmp/term/summary.json" || fail "summary after SIGTERM"
"$bin" run --resume "$tmp/term" --quiet > /dev/null 2>&1 || fail "resume after SIGTERM"
"$bin" run --resume "$tmp/term" --quiet --end-time 1.3 --threads 2 > /dev/null 2>&1 ||
  fail "continuing to a later end time"
same "$tmp/term"

# What a resumed run may not do.
"$bin" run --resume "$tmp/term" --set drive.speed_rpm=40 > /dev/null 2> "$tmp/err"; rc=$?
[[ $rc -eq 2 ]] && grep -q "drive.speed_rpm" "$tmp/err" || fail "changing the speed on resume: rc $rc"
"$bin" run --resume "$tmp/nothing" > /dev/null 2> "$tmp/err"; rc=$?
[[ $rc -ne 0 ]] && grep -q "cannot resume" "$tmp/err" || fail "resuming a folder without checkpoint"
"$bin" run "$case" --resume "$tmp/term" > /dev/null 2> "$tmp/err"; rc=$?
[[ $rc -eq 2 ]] || fail "a scenario file with --resume: rc $rc"
echo "resume: killed, terminated and continued runs equal the uninterrupted run"
