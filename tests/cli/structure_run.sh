#!/usr/bin/env bash
# The FE structure through the command line: a short structure-only run of cases/sala/structure.toml
# (coarsened) writes its VTU frames, probes.csv and the fe_* summary keys; the same run killed
# after a checkpoint and resumed gives the same results and files; a Gmsh mesh runs too; bad
# structure input is refused by key.
set -u
bin="$1"; src="$2"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
source "$src/tests/support/kill_and_resume.sh"
export OMP_NUM_THREADS=1 OMP_WAIT_POLICY=passive  # a small mesh: one thread is fastest
case="$src/cases/sala/structure.toml"
# Coarse (about 100 elements: thick lining, 30 mm lifters, 30 mm elements, 60 mm long), so that
# the sanitizer builds run it in seconds too.
args=(--quiet --set mill.length_m=0.06 --set structure.element_size_m=0.03
      --set structure.lining_thickness_m=0.02 --set mill.lifters.width_m=0.03
      --set mill.lifters.height_m=0.03
      --set drive.start_time_s=0 --set drive.ramp_time_s=0.002 --set analysis.settling_time_s=0.003
      --set output.vtk_interval_s=0.002 --set structure.probe_interval_s=5e-5
      --set checkpoint.interval_s=0.002)

"$bin" run "$case" --out "$tmp/whole" "${args[@]}" --end-time 0.006 > /dev/null 2> "$tmp/err" ||
  fail "structure run: $(cat "$tmp/err")"
/usr/bin/python3 - "$tmp/whole" <<'PY' || fail "structure run outputs"
import json, sys, csv, re
d = sys.argv[1]
s = json.load(open(f"{d}/summary.json"))
for k in ["fe_elements", "fe_nodes", "fe_dt_s", "lifter_von_mises_max_Pa"]:
    assert k in s, k
assert s["completed"] and s["balls"] == 0 and s["fe_elements"] > 50
assert 0 < s["lifter_von_mises_max_Pa"] < 1e9, s["lifter_von_mises_max_Pa"]
assert len(s["lifter_von_mises_max_per_lifter_Pa"]) == 4
rows = list(csv.reader(open(f"{d}/probes.csv")))
assert rows[0][:2] == ["time_s", "lifter0_top_von_mises_Pa"], rows[0][:2]
assert 115 <= len(rows) - 1 <= 125, len(rows)  # 0.006 s at 5e-5 s
assert all(len(r) == len(rows[0]) for r in rows)
pvd = open(f"{d}/series.pvd").read()
frames = re.findall(r'file="(vtk/structure_\d+\.vtu)"', pvd)
assert len(frames) >= 4, frames
head = open(f"{d}/{frames[-1]}", "rb").read(2000).decode("latin-1")
assert 'type="UnstructuredGrid"' in head and f'NumberOfCells="{s["fe_elements"]}"' in head, head[:300]
assert 'Name="von_mises_Pa"' in head and 'Name="displacement_m"' in head
PY

# Killed after its first checkpoint, then resumed: identical results and files.
kill_and_resume_matches "$tmp/whole" "$tmp/killed" "ball_steps_per_s element_steps_per_s" \
  "probes.csv energy.csv torque.csv series.pvd vtk/structure_000003.vtu" \
  "$case" "${args[@]}" --end-time 0.006

# A Gmsh mesh of a lining segment (cases/meshes/lining-segment.msh).
"$bin" run "$case" --out "$tmp/gmsh" --quiet --set structure.mesh_file="../meshes/lining-segment.msh" \
  --set structure.mesh_unit_m=0.001 \
  --set drive.start_time_s=0 --set drive.ramp_time_s=0.001 --set analysis.settling_time_s=0.0015 \
  --set output.vtk_interval_s=0 --end-time 0.002 > /dev/null 2> "$tmp/err" ||
  fail "Gmsh mesh run: $(cat "$tmp/err")"

# Refusals: an STL liner with the FE structure, a missing mesh file, a probe list that is not triples.
expect_input_error() {  # key, then arguments
  local key="$1"; shift
  "$bin" info "$case" "$@" > "$tmp/out" 2>&1; local rc=$?
  [[ $rc -eq 2 ]] || fail "exit code $rc for $*: $(cat "$tmp/out")"
  grep -q "$key" "$tmp/out" || fail "message for $* does not name $key: $(cat "$tmp/out")"
}
# With balls the structure is coupled to them (DEM-FEM), and an STL liner cannot be the FE one.
"$bin" info "$case" --set charge.enabled=true > "$tmp/out" 2>&1 || fail "coupled info: $(cat "$tmp/out")"
grep -q "^coupling .*multi-rate" "$tmp/out" || fail "info does not show the coupling: $(cat "$tmp/out")"
expect_input_error mill.liner_stl --set charge.enabled=true \
  --set "mill.liner_stl=\"$src/tests/fuzz/corpus/stl/ascii_tet.stl\""
expect_input_error structure.mesh_file --set structure.mesh_file=nowhere.msh
expect_input_error structure.probe_points_m --set 'structure.probe_points_m=[0.1, 0.2]'
expect_input_error structure.lifters.c10_Pa --set structure.lifters.model=mooney_rivlin \
  --set structure.lifters.c10_Pa=0 --set structure.lifters.c01_Pa=0
echo "structure run: ok"
