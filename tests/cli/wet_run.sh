#!/usr/bin/env bash
# The wet mill through the command line: a short, coarse run of cases/sala/wet-quick.toml (pulp
# and balls coupled) writes the balls, pulp and mill frames (the mill with the pulp's pressure on
# it), probes.csv and the wet-mill summary keys, with no pulp particle through the mill's walls or
# inside a ball; the same run killed after a checkpoint and resumed gives the same results and
# files; wet-mill input that cannot work is refused by key.
set -u
bin="$1"; src="$2"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
source "$src/tests/support/kill_and_resume.sh"
export OMP_NUM_THREADS=1 OMP_WAIT_POLICY=passive
case="$src/cases/sala/wet-quick.toml"
# A 60 mm slice of the mill (182 balls, about 1 300 pulp particles), the balls settling for 20 ms
# before the pulp is filled in, then 10 ms of the coupled run: seconds, also under the sanitizers.
args=(--quiet --set mill.length_m=0.06 --set pulp.charge_settle_time_s=0.02
      --set drive.start_time_s=0 --set drive.ramp_time_s=0.002 --set analysis.settling_time_s=0.003
      --set output.vtk_interval_s=0.003 --set pulp.probe_interval_s=0.001
      --set 'pulp.probe_points_m=[0.1, 0.0, 0.03]' --set checkpoint.interval_s=0.004
      --set output.torque_full_rate=true)

"$bin" run "$case" --out "$tmp/whole" "${args[@]}" --end-time 0.01 > /dev/null 2> "$tmp/err" ||
  fail "wet run: $(cat "$tmp/err")"
/usr/bin/python3 - "$tmp/whole" <<'PY' || fail "wet run outputs"
import json, sys, csv, re, math
d = sys.argv[1]
s = json.load(open(f"{d}/summary.json"))
assert s["completed"] and s["balls"] > 150 and s["pulp_particles"] > 1000, (s["balls"], s["pulp_particles"])
assert s["pulp_leaked"] == 0 and s["pulp_inside_balls"] == 0, (s["pulp_leaked"], s["pulp_inside_balls"])
assert s["pulp_dem_steps"] > 1 and abs(s["pulp_dt_s"] - s["pulp_dem_steps"] * s["dt_s"]) < 1e-12 * s["pulp_dt_s"]
assert set(s["pulp_pressure_mean_Pa"]) == {"bottom", "pm0"}, s["pulp_pressure_mean_Pa"]
# The bottom probe lies under the pulp, whose level stands about 0.135 m above the shell's
# bottom (J = 30 % bed and 10 % more pulp): 2 kPa at 1 500 kg/m3. Over these first 10 ms the
# pulp, filled at rest around the balls, is still settling onto them: between a quarter and twice
# that hydrostatic head.
assert 500 < s["pulp_pressure_mean_Pa"]["bottom"] < 4000, s["pulp_pressure_mean_Pa"]
assert math.isfinite(s["torque_pulp_share_Nm"])
assert set(s["time_split_s"]) == {"balls", "pulp", "pulp_on_balls"}, s["time_split_s"]
pvd = open(f"{d}/series.pvd").read()
for kind in ["balls", "pulp", "mill"]:
    frames = re.findall(rf'file="(vtk/{kind}_\d+\.vtp)"', pvd)
    assert len(frames) >= 3, (kind, frames)
mill = re.findall(r'file="(vtk/mill_\d+\.vtp)"', pvd)
assert len(mill) == len(set(mill)), "each mill frame once"
head = open(f"{d}/{mill[-1]}", "rb").read(3000).decode("latin-1")
assert 'Name="pulp_pressure_Pa"' in head, head[:400]
rows = list(csv.reader(open(f"{d}/probes.csv")))
assert rows[0] == ["time_s", "bottom_pressure_Pa", "pm0_pressure_Pa"], rows[0]
PY

kill_and_resume_matches "$tmp/whole" "$tmp/killed" \
  "ball_steps_per_s pulp_particle_steps_per_s time_split_s" \
  "probes.csv energy.csv torque.csv series.pvd vtk/pulp_000002.vtp vtk/balls_000002.vtp" \
  "$case" "${args[@]}" --end-time 0.01

# The wet mill on the FE lining (pulp, balls and structure, all coupled): the same slice with a
# steel lining of 30 mm hexahedra. The pulp presses on the lining (its kicks do work on it), the
# coupled energy balance closes, no pulp crosses the deforming lining, the structure's probe rows
# carry the pulp's pressures, and a run killed after a checkpoint and resumed gives the same
# results and files.
fe_args=("${args[@]}" --set 'structure.model="fe"' --set structure.lining_thickness_m=0.01
         --set structure.element_size_m=0.03 --set structure.probe_interval_s=1e-4)
"$bin" run "$case" --out "$tmp/fe" "${fe_args[@]}" --end-time 0.01 > /dev/null 2> "$tmp/err" ||
  fail "wet run on the FE lining: $(cat "$tmp/err")"
/usr/bin/python3 - "$tmp/fe" <<'PY' || fail "wet run on the FE lining: outputs"
import json, sys, csv
d = sys.argv[1]
s = json.load(open(f"{d}/summary.json"))
assert s["completed"] and s["fe_elements"] > 0 and s["pulp_particles"] > 1000
assert s["pulp_leaked"] == 0 and s["pulp_inside_balls"] == 0, (s["pulp_leaked"], s["pulp_inside_balls"])
# The pulp rests on the lining: its weight does work on it as the lining sags (negative: the
# lining pushes back), and its pressure at the bottom is that of the rigid mill's run.
assert s["pulp_work_on_structure_J"] != 0.0
assert 500 < s["pulp_pressure_mean_Pa"]["bottom"] < 4000, s["pulp_pressure_mean_Pa"]
# Balls, pulp and structure together: the coupled balance to 1 % of the work supplied (the
# 10 ms run starts with the pulp settling onto the charge).
assert abs(s["energy_balance_error"]) < 0.01, s["energy_balance_error"]
assert set(s["time_split_s"]) == {"balls", "structure", "pulp", "balls_on_structure", "pulp_on_balls", "pulp_on_structure"}, s["time_split_s"]
rows = list(csv.reader(open(f"{d}/probes.csv")))
assert rows[0][:3] == ["time_s", "bottom_pressure_Pa", "pm0_pressure_Pa"], rows[0]
assert "lifter0_top_von_mises_Pa" in rows[0], rows[0]
assert len(rows) > 50 and float(rows[-1][1]) > 0.0, (len(rows), rows[-1][:3])
PY
kill_and_resume_matches "$tmp/fe" "$tmp/fe_killed" \
  "ball_steps_per_s pulp_particle_steps_per_s time_split_s element_steps_per_s" \
  "probes.csv energy.csv torque.csv series.pvd vtk/pulp_000002.vtp vtk/structure_000002.vtu" \
  "$case" "${fe_args[@]}" --end-time 0.01

# `millsim post --compare`: the two runs' torque side by side (here the run and its resumed twin;
# in use, the wet and the dry mill of one charge).
"$bin" post "$tmp/whole" --compare "$tmp/killed" > "$tmp/out" 2>&1 || fail "post --compare: $(cat "$tmp/out")"
[[ -s "$tmp/whole/compare_torque.png" ]] || fail "post --compare wrote no compare_torque.png"

expect_input_error() {  # key, then arguments
  local key="$1"; shift
  "$bin" info "$case" --set mill.length_m=0.06 "$@" > "$tmp/out" 2>&1; local rc=$?
  [[ $rc -eq 2 ]] || fail "exit code $rc for $*: $(cat "$tmp/out")"
  grep -q "$key" "$tmp/out" || fail "message for $* does not name $key: $(cat "$tmp/out")"
}
expect_input_error pulp.fill_fraction --set pulp.fill_fraction=0.3
expect_input_error pulp.void_excess --set pulp.void_excess=9  # 10 x the voids: more than it holds
# The pulp on the FE lining runs with the charge only.
"$bin" info "$src/cases/sala/water-only.toml" --set 'structure.model="fe"' > "$tmp/out" 2>&1
[[ $? -eq 2 ]] && grep -q charge.enabled "$tmp/out" ||
  fail "pulp on the FE lining without a charge: $(cat "$tmp/out")"
"$bin" info "$case" --set mill.length_m=0.06 > "$tmp/out" 2>&1 || fail "info: $(cat "$tmp/out")"
grep -q "pulp-ball coupling" "$tmp/out" || fail "info does not show the coupling: $(cat "$tmp/out")"
grep -q "warning: the smallest ball is 2.67 pulp spacings" "$tmp/out" ||
  fail "info does not warn about the resolution: $(cat "$tmp/out")"
echo "wet run: ok"
