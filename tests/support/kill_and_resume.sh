# Shared by the command-line tests (source it; it uses their $bin, $tmp and fail()): a run killed
# with SIGKILL after its first checkpoint and resumed must give the same summary and files as the
# same run uninterrupted.
#
# kill_and_resume_matches WHOLE KILLED "MACHINE_KEYS" "FILES" RUN_ARGS...
#   WHOLE: the uninterrupted run's folder; KILLED: the folder for the killed run; MACHINE_KEYS:
#   summary keys that depend on the machine (timings), not compared; FILES: files compared byte
#   for byte; RUN_ARGS: the arguments of `millsim run` (scenario, --set ..., --end-time ...).
kill_and_resume_matches() {
  local whole="$1" killed="$2" machine="$3" files="$4"
  shift 4
  "$bin" run "$@" --out "$killed" > /dev/null 2>&1 &
  local pid=$!
  # Up to 5 minutes for the first checkpoint (the wet mill on the FE lining under the sanitizers
  # needs more than one).
  for _ in $(seq 15000); do [[ -f "$killed/checkpoint.bin" ]] && break; sleep 0.02; done
  kill -KILL $pid 2>/dev/null; wait $pid 2>/dev/null
  [[ -f "$killed/checkpoint.bin" ]] || fail "no checkpoint was written"
  if [[ -f "$killed/summary.json" ]]; then
    echo "the run finished before it was killed: resume not exercised this time"
    return 0
  fi
  "$bin" run --resume "$killed" --quiet > /dev/null 2> "$tmp/err" || fail "resume: $(cat "$tmp/err")"
  /usr/bin/python3 - "$whole" "$killed" "$machine" "$files" <<'PY' || fail "the resumed run differs"
import json, sys
a, b = sys.argv[1], sys.argv[2]
machine, files = set(sys.argv[3].split()) | {"wall_time_s", "threads", "restarts", "charge_placement_wall_s"}, sys.argv[4].split()
sa, sb = json.load(open(f"{a}/summary.json")), json.load(open(f"{b}/summary.json"))
diff = [k for k in sa if k not in machine and sa[k] != sb.get(k)]
assert not diff, f"summary keys differ: {diff}"
for f in files:
    assert open(f"{a}/{f}", "rb").read() == open(f"{b}/{f}", "rb").read(), f
PY
}
