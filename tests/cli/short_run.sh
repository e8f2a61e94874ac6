#!/usr/bin/env bash
# A short dry-mill run through the real binary: every output file is there and well formed.
set -u
bin="$1"; src="$2"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
"$bin" --version | grep -q "millsim" || fail "--version"
"$bin" --help >/dev/null || fail "--help"
"$bin" info "$src/cases/sala/dry.toml" | grep -q "1367 balls" || fail "info: default charge is not 1367 balls"
"$bin" run "$src/cases/sala/dry.toml" --out "$tmp/run" --quiet --end-time 0.35 \
  --set charge.filling_fraction=0.05 --set contact.dt_fraction=0.1 --set drive.start_time_s=0.1 \
  --set drive.ramp_time_s=0.05 --set analysis.settling_time_s=0.2 --set output.vtk_interval_s=0.1 \
  > "$tmp/stdout" 2> "$tmp/stderr" || fail "run failed: $(cat "$tmp/stderr")"
for f in summary.json torque.csv torque_full.csv torque_by_angle.csv energy.csv series.pvd scenario.toml; do
  [[ -s "$tmp/run/$f" ]] || fail "missing $f"
done
[[ "$(head -1 "$tmp/run/torque.csv")" == "time_s,angle_deg,torque_Nm" ]] || fail "torque.csv header"
[[ "$(head -1 "$tmp/run/torque_by_angle.csv")" == "angle_deg,torque_Nm,samples" ]] || fail "torque_by_angle.csv header"
rows=$(($(wc -l < "$tmp/run/torque_by_angle.csv") - 1))
[[ $rows -eq 180 ]] || fail "torque_by_angle.csv has $rows rows, expected 180"
/usr/bin/python3 - "$tmp/run" <<'PY' || fail "summary.json"
import json, sys, os
run = sys.argv[1]
s = json.load(open(os.path.join(run, "summary.json")))
need = ["torque_mean_Nm", "power_net_W", "speed_rpm", "critical_speed_rpm", "balls", "ball_mass_kg",
        "toe_angle_deg", "shoulder_angle_deg", "energy_balance_error", "steps", "dt_s", "wall_time_s",
        "millsim_version", "power_model_morrell_W", "power_model_hogg_fuerstenau_W"]
missing = [k for k in need if k not in s]
assert not missing, f"summary lacks {missing}"
assert s["completed"] is True
assert s["balls"] == 228, s["balls"]
# The placement and the bed it settled into at drive.start_time_s (a thin bed of J = 0.05: no core).
assert s["charge_placement"] == "lattice", s["charge_placement"]
assert s["charge_placement_wall_s"] >= 0.0
assert abs(s["bed_measured_at_s"] - 0.1) < 1e-3, s["bed_measured_at_s"]
assert 0.0 < s["bed_filling_measured"] < 0.2, s["bed_filling_measured"]
assert 0.3 < s["bed_porosity_measured"] < 0.9, s["bed_porosity_measured"]
# The sampled series: 100 Hz from t = 0.
import csv
rows = list(csv.DictReader(open(os.path.join(run, "torque.csv"))))
assert abs(float(rows[1]["time_s"]) - float(rows[0]["time_s"]) - 0.01) < 1e-9
# Every VTK file listed in the series exists.
import re
pvd = open(os.path.join(run, "series.pvd")).read()
files = re.findall(r'file="([^"]+)"', pvd)
assert files and all(os.path.exists(os.path.join(run, f)) for f in files)
PY
# `millsim post` replays torque_full.csv through the same meter: the same mean torque, and plots.
before=$(/usr/bin/python3 -c "import json;print(json.load(open('$tmp/run/summary.json'))['torque_mean_Nm'])")
"$bin" post "$tmp/run" > "$tmp/post" 2>&1 || fail "post: $(cat "$tmp/post")"
/usr/bin/python3 - "$tmp/run" "$before" <<'PY' || fail "post changed the result"
import json, sys
s = json.load(open(sys.argv[1] + "/summary.json"))
before = float(sys.argv[2])
assert abs(s["torque_mean_Nm"] - before) <= 1e-9 * abs(before), (s["torque_mean_Nm"], before)
PY
for f in torque_time.png torque_angle.png energy.png; do [[ -s "$tmp/run/$f" ]] || fail "post did not plot $f"; done
"$bin" post "$tmp/run" --no-plots --set analysis.settling_time_s=0.25 > /dev/null || fail "post with a new settling time"
"$bin" post "$tmp/run" --set drive.speed_rpm=3 > /dev/null 2>&1; [[ $? -eq 2 ]] || fail "post accepted a non-analysis key"
# The run's checks of the analysis keys hold in post: no settling time at or after the run's end.
"$bin" post "$tmp/run" --no-plots --set analysis.settling_time_s=0.35 > /dev/null 2> "$tmp/post_err"
[[ $? -eq 2 ]] && grep -q "analysis.settling_time_s = 0.35: expected less than run.end_time_s" "$tmp/post_err" \
  || fail "post accepted a settling time at the end of the run: $(cat "$tmp/post_err")"
# A run without torque_full.csv (output.torque_full_rate = false): post replays torque.csv, says
# so, gives the same mean torque, keeps torque.csv, and refuses a finer rate than the file's.
"$bin" post "$tmp/run" --no-plots > /dev/null || fail "post back to the run's settings"
cp -r "$tmp/run" "$tmp/sampled"
rm "$tmp/sampled/torque_full.csv"
cp "$tmp/sampled/torque.csv" "$tmp/torque_before.csv"
"$bin" post "$tmp/sampled" --no-plots > "$tmp/post" 2>&1 || fail "post from torque.csv: $(cat "$tmp/post")"
grep -q "from torque.csv" "$tmp/post" || fail "post did not say it used torque.csv: $(cat "$tmp/post")"
cmp -s "$tmp/sampled/torque.csv" "$tmp/torque_before.csv" || fail "post rewrote torque.csv"
/usr/bin/python3 - "$tmp/sampled" "$before" <<'PY' || fail "post from torque.csv changed the result"
import json, sys
s = json.load(open(sys.argv[1] + "/summary.json"))
before = float(sys.argv[2])
assert s["postprocessed"]["source"] == "torque.csv", s["postprocessed"]
assert abs(s["torque_mean_Nm"] - before) <= 1e-9 * abs(before), (s["torque_mean_Nm"], before)
PY
"$bin" post "$tmp/sampled" --no-plots --set analysis.sample_rate_hz=200 > /dev/null 2> "$tmp/post_err"
[[ $? -eq 2 ]] && grep -q "analysis.sample_rate_hz" "$tmp/post_err" \
  || fail "post from torque.csv accepted a finer rate: $(cat "$tmp/post_err")"
echo "short run: all outputs present and well formed; post reproduces the analysis"
