#!/usr/bin/env bash
# A periodic slice of the SALA mill from the command line: it runs with no end walls and open
# lifters, keeps every ball inside [0, L) along the axis, and reports the torque per metre; what
# does not wrap across the ends (an STL liner), a conflict with mill.end_walls and a slice too
# short for the neighbour grid are refused with exit code 2, naming the key. The FE lining of
# dry-elastic.toml on a slice, its two ends tied, runs with its energy balanced. (The pulp on a
# periodic slice: periodic_pulp.sh.)
set -u
bin="$1"; src="$2"
case_file="$src/cases/sala/dry.toml"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
export OMP_NUM_THREADS=1 OMP_WAIT_POLICY=passive
periodic=(--set mill.axial_boundary=periodic --set mill.end_walls=false --set mill.length_m=0.08)

refused() {
  local key="$1" fragment="$2"; shift 2
  timeout 120 "$bin" run "$case_file" --quiet --out "$tmp/refused" "$@" >"$tmp/out" 2>"$tmp/err"
  local rc=$?
  [[ $rc -eq 2 ]] || fail "exit code $rc (expected 2) for: $* ; stderr: $(cat "$tmp/err")"
  grep -qF -- "$key" "$tmp/err" || fail "message does not name $key for: $* ; $(cat "$tmp/err")"
  grep -qF -- "$fragment" "$tmp/err" || fail "message lacks '$fragment' for: $* ; $(cat "$tmp/err")"
}
refused mill.end_walls "no end walls" --set mill.axial_boundary=periodic
refused mill.length_m "at least 3.2" --set mill.axial_boundary=periodic --set mill.end_walls=false \
  --set mill.length_m=0.05
printf 'solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid t\n' >"$tmp/liner.stl"
refused mill.axial_boundary "STL liner" "${periodic[@]}" --set "mill.liner_stl=\"$tmp/liner.stl\""

# 0.15 s of a slice 4 ball diameters long, turning from 0.05 s: balls cross the seam.
timeout 300 "$bin" run "$case_file" --quiet --out "$tmp/run" "${periodic[@]}" --end-time 0.15 \
  --set drive.start_time_s=0.05 --set drive.ramp_time_s=0.05 --set analysis.settling_time_s=0.1 \
  --set output.vtk_interval_s=0.05 >"$tmp/out" 2>"$tmp/err" || fail "periodic run: $(cat "$tmp/err")"
/usr/bin/python3 - "$tmp/run" <<'PY' || fail "summary.json of the periodic slice"
import json, sys
s = json.load(open(sys.argv[1] + "/summary.json"))
assert s["completed"] is True
# N = J (1 − φ) π R² L / (π d³ / 6) = 0.3 · 0.6 · π · 0.15² · 0.08 / (π · 0.02³ / 6) = 243.
assert s["balls"] == 243, s["balls"]
assert abs(s["torque_per_length_Nm_per_m"] - s["torque_mean_Nm"] / 0.08) < 1e-9 * abs(s["torque_mean_Nm"])
PY
# The last frame: every ball inside the slice along the axis (the VTK's appended raw points).
/usr/bin/python3 - "$tmp/run" <<'PY' || fail "balls outside the slice"
import glob, re, struct, sys
frame = sorted(glob.glob(sys.argv[1] + "/vtk/balls_*.vtp"))[-1]
b = open(frame, "rb").read()
n = int(re.search(rb'NumberOfPoints="(\d+)"', b).group(1))
off = int(re.search(rb'Name="Points" NumberOfComponents="3" format="appended" offset="(\d+)"', b).group(1))
data = b[b.index(b"_", b.index(b"<AppendedData")) + 1:]
size = struct.unpack_from("<Q", data, off)[0]
xyz = struct.unpack_from(f"<{3 * n}d", data, off + 8)
z = xyz[2::3]
assert size == 24 * n and len(z) == 243, (size, n)
assert all(0.0 <= v < 0.08 for v in z), (min(z), max(z))
PY
# The FE lining on a 0.09 m slice (three elements along it, the ends tied), 20 ms turning.
timeout 300 "$bin" run "$src/cases/sala/dry-elastic.toml" --quiet --out "$tmp/fe" \
  --set mill.axial_boundary=periodic --set mill.end_walls=false --set mill.length_m=0.09 \
  --end-time 0.02 --set drive.start_time_s=0 --set drive.ramp_time_s=0.005 \
  --set analysis.settling_time_s=0.01 --set output.vtk_interval_s=0.01 >"$tmp/out" 2>"$tmp/err" ||
  fail "FE slice: $(cat "$tmp/err")"
/usr/bin/python3 - "$tmp/fe" <<'PY' || fail "summary.json of the FE slice"
import json, sys
s = json.load(open(sys.argv[1] + "/summary.json"))
assert s["completed"] is True and s["fe_nodes"] > 0 and s["balls"] > 200, (s["fe_nodes"], s["balls"])
# The tied ends exchange no work: the balls', the structure's and the drive's energies balance
# as in the closed mill (its gate, docs/theory.md).
assert abs(s["energy_balance_error"]) < 0.01, s["energy_balance_error"]
PY
echo "periodic_slice: ok"
