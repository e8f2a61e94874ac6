#!/usr/bin/env bash
# The pulp through the command line: a short, coarse run of cases/sala/water-only.toml writes the
# pulp VTP frames, probes.csv (pressure), the pulp columns of energy.csv and the pulp_* summary
# keys with no particle lost; the same run killed after a checkpoint and resumed gives the same
# results and files; pulp input that cannot work is refused by key.
set -u
bin="$1"; src="$2"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
source "$src/tests/support/kill_and_resume.sh"
export OMP_NUM_THREADS=1 OMP_WAIT_POLICY=passive
case="$src/cases/sala/water-only.toml"
# Coarse: dp = 15 mm (a tenth of the radius, about 800 particles) in a 0.15 m long drum.
args=(--quiet --set pulp.dp_m=0.015 --set mill.length_m=0.15 --set mill.lifters.height_m=0.03
      --set mill.lifters.width_m=0.03 --set 'pulp.probe_points_m=[0.1, 0.0, 0.075]'
      --set drive.start_time_s=0.02 --set drive.ramp_time_s=0.03 --set analysis.settling_time_s=0.05
      --set output.vtk_interval_s=0.02 --set checkpoint.interval_s=0.03)

"$bin" run "$case" --out "$tmp/whole" "${args[@]}" --end-time 0.1 > /dev/null 2> "$tmp/err" ||
  fail "pulp run: $(cat "$tmp/err")"
/usr/bin/python3 - "$tmp/whole" <<'PY' || fail "pulp run outputs"
import json, sys, csv, re
d = sys.argv[1]
s = json.load(open(f"{d}/summary.json"))
for k in ["pulp_particles", "pulp_mass_kg", "pulp_pressure_max_Pa", "pulp_dp_m", "pulp_dt_s"]:
    assert k in s, k
assert s["completed"] and s["balls"] == 0 and s["pulp_particles"] > 500, s["pulp_particles"]
assert s["pulp_leaked"] == 0, s["pulp_leaked"]
# At least the hydrostatic pressure of the deepest water (~0.1 m: rho g h = 1 kPa, 300 Pa allows
# for the coarse lattice), at most the water-hammer pressure of a lifter striking the water at the
# shell speed (rho c0 omega R, 22 kPa) over the hydrostatic head of the full diameter (3 kPa).
c0, wr = s["pulp_speed_of_sound_m_s"], s["speed_rpm"] * 2 * 3.14159 / 60 * 0.15
assert 300 < s["pulp_pressure_max_Pa"] < 1000 * c0 * wr + 1000 * 9.81 * 0.3, s["pulp_pressure_max_Pa"]
rows = list(csv.reader(open(f"{d}/probes.csv")))
assert rows[0] == ["time_s", "bottom_pressure_Pa", "pm0_pressure_Pa"], rows[0]
assert 9 <= len(rows) - 1 <= 12, len(rows)  # 0.1 s at 100 Hz
energy = list(csv.reader(open(f"{d}/energy.csv")))
assert "pulp_kinetic_J" in energy[0] and "pulp_dissipated_J" in energy[0], energy[0]
pvd = open(f"{d}/series.pvd").read()
frames = re.findall(r'file="(vtk/pulp_\d+\.vtp)"', pvd)
assert len(frames) >= 5, frames
head = open(f"{d}/{frames[-1]}", "rb").read(3000).decode("latin-1")
assert f'NumberOfPoints="{s["pulp_particles"]}"' in head, head[:300]
assert 'Name="pressure_Pa"' in head and 'Name="velocity_m_s"' in head
PY

# Killed after its first checkpoint, then resumed: identical results and files.
kill_and_resume_matches "$tmp/whole" "$tmp/killed" "ball_steps_per_s pulp_particle_steps_per_s" \
  "probes.csv energy.csv torque.csv series.pvd vtk/pulp_000003.vtp" \
  "$case" "${args[@]}" --end-time 0.1

expect_input_error() {  # key, then arguments
  local key="$1"; shift
  "$bin" info "$case" "$@" > "$tmp/out" 2>&1; local rc=$?
  [[ $rc -eq 2 ]] || fail "exit code $rc for $*: $(cat "$tmp/out")"
  grep -q "$key" "$tmp/out" || fail "message for $* does not name $key: $(cat "$tmp/out")"
}
expect_input_error pulp.fill_fraction --set charge.enabled=true
expect_input_error structure.model --set 'structure.model="fe"'
expect_input_error pulp.dp_m --set pulp.dp_m=0.05
expect_input_error pulp.volume_l --set pulp.volume_l=100
expect_input_error mill.end_walls --set mill.end_walls=false
expect_input_error pulp.probe_points_m --set 'pulp.probe_points_m=[0.1]'
"$bin" info "$case" > "$tmp/out" 2>&1 || fail "info: $(cat "$tmp/out")"
grep -q "^pulp  .*particles" "$tmp/out" || fail "info does not show the pulp: $(cat "$tmp/out")"
echo "pulp run: ok"
