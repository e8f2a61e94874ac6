#!/usr/bin/env bash
# The dry mill on 2 ranks (mpirun) against 1: the slabs reproduce one rank's trajectories bit for
# bit, so the torque series, the mean torque, the charge shape and the collision counts agree to
# round-off (sums over balls in another order); the ball count is conserved; rank 0 writes one
# set of files and nothing of the other rank is left. The wet mill (pulp and balls) likewise, to
# round-off that the charge amplifies, and the mill with the FE structure too.
set -u
bin="$1"; src="$2"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
command -v mpirun >/dev/null || fail "mpirun not found (bash scripts/setup.sh installs openmpi-bin)"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=1
mpi() { mpirun -np 2 --oversubscribe -x OMP_NUM_THREADS "$bin" "$@"; }
short=(--quiet --set charge.filling_fraction=0.05 --set contact.dt_fraction=0.1
       --set drive.start_time_s=0.1 --set drive.ramp_time_s=0.05 --set analysis.settling_time_s=0.2
       --set output.vtk_interval_s=0.1)
case="$src/cases/sala/dry.toml"

"$bin" info "$case" --ranks 2 > "$tmp/info" || fail "info --ranks 2"
grep -q "decomposition       2 ranks, slabs along the axis cut at z = 0.225 m" "$tmp/info" ||
  fail "info: no decomposition line: $(cat "$tmp/info")"
grep -q "load balance        balls per rank 717 / 650" "$tmp/info" || fail "info: load balance"

"$bin" run "$case" --out "$tmp/one" --end-time 0.35 "${short[@]}" > /dev/null 2> "$tmp/one.err" ||
  fail "1 rank: $(cat "$tmp/one.err")"
mpi run "$case" --out "$tmp/two" --end-time 0.35 "${short[@]}" > "$tmp/two.out" 2> "$tmp/two.err" ||
  fail "2 ranks: $(cat "$tmp/two.err")"
[[ $(grep -c '"torque_mean_Nm"' "$tmp/two.out") -eq 1 ]] ||
  fail "2 ranks: the summary was printed by more than rank 0"
ls -a "$tmp/two" | grep -q '^\.rank' && fail "2 ranks: a rank's scratch folder was left"
/usr/bin/python3 - "$tmp/one" "$tmp/two" <<'PY' || fail "2 ranks differ from 1"
import csv, json, os, re, sys
one, two = sys.argv[1], sys.argv[2]
a = json.load(open(os.path.join(one, "summary.json")))
b = json.load(open(os.path.join(two, "summary.json")))
assert b["ranks"] == 2 and a["ranks"] == 1, (a["ranks"], b["ranks"])
assert b["completed"] is True
# Every ball owned by exactly one rank at the end: the counts add up to the charge.
assert sum(b["rank_balls"]) == b["balls"] == a["balls"] == 228, (b["rank_balls"], b["balls"])
assert min(b["rank_balls"]) > 0, b["rank_balls"]
rel = lambda x, y: abs(x - y) / max(abs(y), 1e-30)
# Round-off of sums over balls in another order, nothing more (the two runs are asked to agree
# within 1 %).
for k in ["torque_mean_Nm", "power_net_W", "torque_std_Nm"]:
    assert rel(b[k], a[k]) < 1e-9, (k, a[k], b[k])
assert abs(b["energy_balance_error"] - a["energy_balance_error"]) < 1e-9
for k in ["toe_angle_deg", "shoulder_angle_deg", "steps", "neighbour_rebuilds"]:
    assert b[k] == a[k], (k, a[k], b[k])
ta = list(csv.reader(open(os.path.join(one, "torque.csv"))))[1:]
tb = list(csv.reader(open(os.path.join(two, "torque.csv"))))[1:]
assert len(ta) == len(tb) > 30
for ra, rb in zip(ta, tb):
    assert ra[0] == rb[0] and abs(float(ra[2]) - float(rb[2])) <= 1e-9 * (1 + abs(float(ra[2]))), (ra, rb)
ca = list(csv.DictReader(open(os.path.join(one, "collisions.csv"))))
cb = list(csv.DictReader(open(os.path.join(two, "collisions.csv"))))
assert [r["ball_ball_count"] for r in ca] == [r["ball_ball_count"] for r in cb]
assert [r["ball_liner_count"] for r in ca] == [r["ball_liner_count"] for r in cb]
# One set of frames, every ball in each.
pvd = open(os.path.join(two, "series.pvd")).read()
files = re.findall(r'file="([^"]+)"', pvd)
assert files and all(os.path.exists(os.path.join(two, f)) for f in files)
balls = [f for f in files if "balls_" in f]
assert balls
for f in balls:
    head = open(os.path.join(two, f), "rb").read(4000).decode("latin-1")
    assert 'NumberOfPoints="228"' in head, f
PY

# Checkpoints over ranks: each rank writes its own; a run stopped at 0.25 s and resumed on 2 ranks
# to 0.35 s gives the uninterrupted run's results exactly; resuming on 1 rank is refused.
mpi run "$case" --out "$tmp/part" --end-time 0.25 "${short[@]}" > /dev/null 2> "$tmp/part.err" ||
  fail "2 ranks to 0.25 s: $(cat "$tmp/part.err")"
[[ -s "$tmp/part/checkpoint.bin" && -s "$tmp/part/checkpoint.rank1.bin" ]] ||
  fail "2 ranks: no checkpoint of each rank: $(ls "$tmp/part")"
"$bin" run --resume "$tmp/part" --end-time 0.35 --quiet > /dev/null 2> "$tmp/one-resume.err"
code=$?
[[ $code -ne 0 ]] || fail "a 2-rank checkpoint resumed on 1 rank"
grep -q "resume on the same number of ranks" "$tmp/one-resume.err" ||
  fail "resume on 1 rank: message: $(cat "$tmp/one-resume.err")"
mpi run --resume "$tmp/part" --end-time 0.35 --quiet > /dev/null 2> "$tmp/resume.err" ||
  fail "resume on 2 ranks: $(cat "$tmp/resume.err")"
/usr/bin/python3 - "$tmp/two" "$tmp/part" <<'PY' || fail "the resumed 2-rank run differs from the uninterrupted one"
import json, os, sys
a = json.load(open(os.path.join(sys.argv[1], "summary.json")))
b = json.load(open(os.path.join(sys.argv[2], "summary.json")))
assert b["completed"] is True and b["restarts"] == 1, (b["completed"], b["restarts"])
for k in ["torque_mean_Nm", "torque_std_Nm", "power_net_W", "energy_balance_error", "steps",
          "toe_angle_deg", "shoulder_angle_deg", "neighbour_rebuilds", "rank_balls"]:
    assert a[k] == b[k], (k, a[k], b[k])
ta = open(os.path.join(sys.argv[1], "torque.csv")).read()
tb = open(os.path.join(sys.argv[2], "torque.csv")).read()
assert ta == tb, "torque.csv differs"
PY

# Interrupted through mpirun (SIGTERM reaches every rank; they stop at the same step, each writes
# its checkpoint), then resumed: again the uninterrupted run's results exactly. (mpirun itself
# exits with 1 for a job whose ranks stopped on a signal; each rank exits with 130.)
# (Run towards 0.6 s and stopped once rank 0's progress line shows t >= 0.05 s: the ranks then
# handle signals, and the stop comes well before the reference's 0.35 s, to which the run is
# resumed, on a fast machine as on a slow one. A fixed wait of 2.5 s reached 0.36 s on an idle
# machine.)
mpirun -np 2 --oversubscribe -x OMP_NUM_THREADS "$bin" run "$case" --out "$tmp/int" --end-time 0.6 \
  "${short[@]:1}" --set output.progress_interval_s=0.05 > /dev/null 2> "$tmp/int.err" &
pid=$!  # mpirun itself (not a subshell), which passes the signal on to the ranks
for _ in $(seq 1200); do
  t=$(grep -oE 't = [0-9.]+' "$tmp/int.err" 2>/dev/null | tail -1 | cut -d' ' -f3)
  [[ -n $t ]] && awk -v t="$t" 'BEGIN { exit !(t >= 0.05) }' && break
  sleep 0.05
done
kill -TERM $pid
wait $pid
grep -q '"completed": false' "$tmp/int/summary.json" ||
  fail "interrupted on 2 ranks: not marked incomplete: $(cat "$tmp/int.err")"
[[ $(grep -c "millsim: interrupted" "$tmp/int.err") -eq 2 ]] ||
  fail "interrupted on 2 ranks: not both ranks stopped cleanly: $(cat "$tmp/int.err")"
mpi run --resume "$tmp/int" --end-time 0.35 --quiet > /dev/null 2> "$tmp/int-resume.err" ||
  fail "resume after the interruption: $(cat "$tmp/int-resume.err")"
/usr/bin/python3 - "$tmp/two" "$tmp/int" <<'PY' || fail "the interrupted 2-rank run differs from the uninterrupted one"
import json, os, sys
a = json.load(open(os.path.join(sys.argv[1], "summary.json")))
b = json.load(open(os.path.join(sys.argv[2], "summary.json")))
assert b["completed"] is True and b["restarts"] == 1, (b["completed"], b["restarts"])
for k in ["torque_mean_Nm", "torque_std_Nm", "power_net_W", "steps", "toe_angle_deg",
          "shoulder_angle_deg", "neighbour_rebuilds", "rank_balls"]:
    assert a[k] == b[k], (k, a[k], b[k])
assert open(os.path.join(sys.argv[1], "torque.csv")).read() == \
       open(os.path.join(sys.argv[2], "torque.csv")).read(), "torque.csv differs"
PY

# The wet mill (balls and pulp, SPH-DEM) on 2 ranks against 1. The pulp's pair sums run in
# another order over ranks (its neighbours are numbered differently), so the runs agree to
# round-off at first, and the charge's contacts amplify it (the series part after some 30 ms, the
# means then agree to about 1 %, not asserted here for a run this short): the torque of the first
# 15 ms must agree to 1e-9, and no pulp particle or ball is lost or duplicated.
wet=(--quiet --set charge.filling_fraction=0.05 --set pulp.charge_settle_time_s=0.05
     --set drive.start_time_s=0.02 --set drive.ramp_time_s=0.05 --set analysis.settling_time_s=0.1
     --set output.vtk_interval_s=0.1)
wcase="$src/cases/sala/wet-quick.toml"
"$bin" info "$wcase" --ranks 2 > "$tmp/winfo" 2>/dev/null || fail "info --ranks 2 (wet)"
grep -q "pulp balance        particles per rank 4938 / 5015" "$tmp/winfo" ||
  fail "info: no pulp balance line: $(cat "$tmp/winfo")"
"$bin" run "$wcase" --out "$tmp/wet1" --end-time 0.2 "${wet[@]}" > /dev/null 2> "$tmp/wet1.err" ||
  fail "wet, 1 rank: $(cat "$tmp/wet1.err")"
mpi run "$wcase" --out "$tmp/wet2" --end-time 0.2 "${wet[@]}" > /dev/null 2> "$tmp/wet2.err" ||
  fail "wet, 2 ranks: $(cat "$tmp/wet2.err")"
ls -a "$tmp/wet2" | grep -q '^\.rank' && fail "wet, 2 ranks: a rank's scratch folder was left"
/usr/bin/python3 - "$tmp/wet1" "$tmp/wet2" <<'PY' || fail "the wet mill on 2 ranks differs from 1"
import csv, json, os, re, sys
one, two = sys.argv[1], sys.argv[2]
a = json.load(open(os.path.join(one, "summary.json")))
b = json.load(open(os.path.join(two, "summary.json")))
assert b["ranks"] == 2 and b["completed"] is True
assert sum(b["rank_pulp_particles"]) == b["pulp_particles"] == a["pulp_particles"], \
    (b["rank_pulp_particles"], b["pulp_particles"], a["pulp_particles"])
assert min(b["rank_pulp_particles"]) > 0 and min(b["rank_balls"]) > 0
assert sum(b["rank_balls"]) == b["balls"] == a["balls"]
# The masses are summed in another order: round-off only.
assert abs(b["pulp_mass_kg"] - a["pulp_mass_kg"]) <= 1e-12 * a["pulp_mass_kg"]
assert b["pulp_leaked"] == 0 and b["pulp_inside_balls"] == a["pulp_inside_balls"] == 0
ta = list(csv.reader(open(os.path.join(one, "torque_full.csv"))))[1:]
tb = list(csv.reader(open(os.path.join(two, "torque_full.csv"))))[1:]
assert len(ta) == len(tb) > 3000
early = [(ra, rb) for ra, rb in zip(ta, tb) if float(ra[0]) <= 0.015]
assert len(early) > 3000
for ra, rb in early:
    x, y = float(ra[2]), float(rb[2])
    assert ra[0] == rb[0] and abs(x - y) <= 1e-9 * (abs(x) + 1e-3), (ra, rb)
# One set of frames: every pulp particle in each pulp frame.
pvd = open(os.path.join(two, "series.pvd")).read()
pulp = [f for f in re.findall(r'file="([^"]+)"', pvd) if "pulp_" in f]
assert pulp
for f in pulp:
    head = open(os.path.join(two, f), "rb").read(4000).decode("latin-1")
    assert 'NumberOfPoints="%d"' % b["pulp_particles"] in head, f
PY
# Stopped at 0.13 s and resumed on 2 ranks: the uninterrupted 2-rank run exactly.
mpi run "$wcase" --out "$tmp/wetp" --end-time 0.13 "${wet[@]}" > /dev/null 2> "$tmp/wetp.err" ||
  fail "wet, 2 ranks to 0.13 s: $(cat "$tmp/wetp.err")"
mpi run --resume "$tmp/wetp" --end-time 0.2 --quiet > /dev/null 2> "$tmp/wetr.err" ||
  fail "wet, resume on 2 ranks: $(cat "$tmp/wetr.err")"
cmp -s "$tmp/wet2/torque.csv" "$tmp/wetp/torque.csv" ||
  fail "wet: the resumed 2-rank run's torque.csv differs from the uninterrupted one"
/usr/bin/python3 - "$tmp/wet2" "$tmp/wetp" <<'PY' || fail "wet: the resumed 2-rank run differs"
import json, os, sys
a = json.load(open(os.path.join(sys.argv[1], "summary.json")))
b = json.load(open(os.path.join(sys.argv[2], "summary.json")))
assert b["restarts"] == 1
for k in ["torque_mean_Nm", "pulp_energy_J", "pulp_wall_corrections", "pulp_work_on_balls_J",
          "rank_pulp_particles", "torque_pulp_share_Nm"]:
    assert a[k] == b[k], (k, a[k], b[k])
PY

# The mill with the FE structure (balls on the lining and lifters, DEM-FEM): the loads a node of
# the structure gets from the contacts of two ranks are summed in another order than one rank sums
# them, so the run departs from one rank's by round-off, which the settling charge amplifies.
# While the charge falls onto the lining (to 0.07 s) the torque series agree to 1e-9 relative;
# every ball is owned once; the structure's frames hold every node and element; the probes' rows
# come from the nodes' and elements' owners (the same as one rank's at the start).
fe_case="$src/cases/sala/dry-elastic.toml"
fe_short=(--set drive.start_time_s=0.05 --set drive.ramp_time_s=0.02 --set analysis.settling_time_s=0.08)
# 600 elements in 15 layers of 40 along the 0.45 m axis: the cut at 0.225 m halves the 8th layer,
# whose centroids lie on it and go to the upper slab: 7 and 8 layers.
"$bin" info "$fe_case" --ranks 2 > "$tmp/fe-info" || fail "info --ranks 2 (FE)"
grep -q "structure balance   elements per rank 280 / 320" "$tmp/fe-info" ||
  fail "info: no structure balance line: $(cat "$tmp/fe-info")"
"$bin" run "$fe_case" --out "$tmp/fe1" --end-time 0.12 "${short[@]}" "${fe_short[@]}" > /dev/null 2> "$tmp/fe1.err" ||
  fail "FE structure, 1 rank: $(cat "$tmp/fe1.err")"
mpi run "$fe_case" --out "$tmp/fe2" --end-time 0.12 "${short[@]}" "${fe_short[@]}" > /dev/null 2> "$tmp/fe2.err" ||
  fail "FE structure, 2 ranks: $(cat "$tmp/fe2.err")"
/usr/bin/python3 - "$tmp/fe1" "$tmp/fe2" <<'PY' || fail "FE structure: 2 ranks differ from 1"
import csv, json, os, re, sys
one, two = sys.argv[1], sys.argv[2]
a = json.load(open(os.path.join(one, "summary.json")))
b = json.load(open(os.path.join(two, "summary.json")))
assert b["ranks"] == 2 and b["completed"] is True
assert sum(b["rank_balls"]) == b["balls"] == a["balls"], (b["rank_balls"], b["balls"])
assert min(b["rank_balls"]) > 0, b["rank_balls"]
assert b["fe_elements"] == a["fe_elements"] and b["steps"] == a["steps"]
ta = list(csv.reader(open(os.path.join(one, "torque.csv"))))[1:]
tb = list(csv.reader(open(os.path.join(two, "torque.csv"))))[1:]
assert len(ta) == len(tb) > 10
early = [(float(x[2]), float(y[2])) for x, y in zip(ta, tb) if float(x[0]) <= 0.07]
assert len(early) >= 7
for x, y in early:
    assert abs(x - y) <= 1e-9 * abs(x) + 1e-12, (x, y)
pa = list(csv.reader(open(os.path.join(one, "probes.csv"))))
pb = list(csv.reader(open(os.path.join(two, "probes.csv"))))
assert pa[0] == pb[0] and len(pa) == len(pb) > 2
for x, y in zip(pa[1][1:], pb[1][1:]):  # the first sub-step after t = 0
    assert abs(float(x) - float(y)) <= 1e-9 * abs(float(x)) + 1e-15, (x, y)
pvd = open(os.path.join(two, "series.pvd")).read()
frames = [f for f in re.findall(r'file="([^"]+)"', pvd) if "structure_" in f]
assert frames, pvd
vtu = open(os.path.join(two, frames[-1]), "rb").read(4096).decode("latin-1")
m = re.search(r'NumberOfPoints="(\d+)" NumberOfCells="(\d+)"', vtu)
assert m and int(m.group(1)) == a["fe_nodes"] and int(m.group(2)) == a["fe_elements"], m
PY
# Stopped at 0.09 s (balls on the lining, contact histories in every rank's checkpoint) and
# resumed on 2 ranks: the uninterrupted 2-rank run exactly.
mpi run "$fe_case" --out "$tmp/fep" --end-time 0.09 "${short[@]}" "${fe_short[@]}" > /dev/null 2> "$tmp/fep.err" ||
  fail "FE structure, 2 ranks to 0.09 s: $(cat "$tmp/fep.err")"
mpi run --resume "$tmp/fep" --end-time 0.12 --quiet > /dev/null 2> "$tmp/fer.err" ||
  fail "FE structure, resume on 2 ranks: $(cat "$tmp/fer.err")"
for f in torque.csv probes.csv; do
  cmp -s "$tmp/fe2/$f" "$tmp/fep/$f" ||
    fail "FE structure: the resumed 2-rank run's $f differs from the uninterrupted one"
done
/usr/bin/python3 - "$tmp/fe2" "$tmp/fep" <<'PY' || fail "FE structure: the resumed 2-rank run differs"
import json, os, sys
a = json.load(open(os.path.join(sys.argv[1], "summary.json")))
b = json.load(open(os.path.join(sys.argv[2], "summary.json")))
assert b["restarts"] == 1
for k in ["torque_mean_Nm", "structure_contacts", "lifter_von_mises_max_Pa", "energy_J",
          "structure_energy_J", "rank_balls", "charge_energy_balance_error"]:
    assert a[k] == b[k], (k, a[k], b[k])
PY
# The full wet mill, pulp and balls on the FE lining (SPH-FEM and DEM-FEM over ranks), short and
# coarse: the pulp's share of its load on a node goes to the node's owner too. The pulp's sums and
# the structure's node loads run in another order, so the run departs from one rank's from the
# first steps (4e-7 relative at 10 ms, measured): the torque series of the first 20 ms agree to
# 1e-5, the pulp's work on the structure to 1e-5; balls, pulp particles and pulp mass conserved.
wfe=(--quiet --set pulp.dp_m=0.0075 --set charge.filling_fraction=0.05
     --set pulp.charge_settle_time_s=0.03 --set drive.start_time_s=0.03 --set drive.ramp_time_s=0.02
     --set analysis.settling_time_s=0.05 --set contact.dt_fraction=0.1 --set output.vtk_interval_s=0.03)
"$bin" run "$src/cases/sala/wet.toml" --out "$tmp/wfe1" --end-time 0.06 "${wfe[@]}" > /dev/null 2> "$tmp/wfe1.err" ||
  fail "wet on the FE lining, 1 rank: $(cat "$tmp/wfe1.err")"
mpi run "$src/cases/sala/wet.toml" --out "$tmp/wfe2" --end-time 0.06 "${wfe[@]}" > /dev/null 2> "$tmp/wfe2.err" ||
  fail "wet on the FE lining, 2 ranks: $(cat "$tmp/wfe2.err")"
/usr/bin/python3 - "$tmp/wfe1" "$tmp/wfe2" <<'PY' || fail "wet on the FE lining: 2 ranks differ from 1"
import csv, json, os, sys
a = json.load(open(os.path.join(sys.argv[1], "summary.json")))
b = json.load(open(os.path.join(sys.argv[2], "summary.json")))
assert b["ranks"] == 2 and b["completed"] is True
assert sum(b["rank_balls"]) == b["balls"] == a["balls"], (b["rank_balls"], a["balls"])
assert sum(b["rank_pulp_particles"]) == b["pulp_particles"] == a["pulp_particles"]
assert abs(b["pulp_mass_kg"] - a["pulp_mass_kg"]) <= 1e-12 * a["pulp_mass_kg"]
assert b["pulp_leaked"] == 0 and b["pulp_inside_balls"] == 0
w1, w2 = a["pulp_work_on_structure_J"], b["pulp_work_on_structure_J"]
assert w1 != 0.0 and abs(w2 - w1) <= 1e-5 * abs(w1), (w1, w2)
ta = list(csv.reader(open(os.path.join(sys.argv[1], "torque.csv"))))[1:]
tb = list(csv.reader(open(os.path.join(sys.argv[2], "torque.csv"))))[1:]
early = [(float(x[2]), float(y[2])) for x, y in zip(ta, tb) if float(x[0]) <= 0.02]
assert len(early) >= 2
for x, y in early:
    assert abs(x - y) <= 1e-5 * abs(x) + 1e-12, (x, y)
PY
# Periodic slices on 2 ranks against 1: the first and the last slab meet across the seam. The dry
# slice (balls crossing the seam and the cut) to round-off as the closed mill; the wet slice over
# its first 10 ms, as the wet mill's first 15 ms above. The FE lining's ties would join the
# first and the last slab: refused on ranks.
slice=(--quiet --set mill.axial_boundary=periodic --set mill.end_walls=false)
dslice=("${slice[@]}" --set mill.length_m=0.1 --set contact.dt_fraction=0.1
        --set drive.start_time_s=0.05 --set drive.ramp_time_s=0.05 --set analysis.settling_time_s=0.1
        --set output.vtk_interval_s=0.1)
wslice=("${slice[@]}" --set mill.length_m=0.09 --set pulp.charge_settle_time_s=0.02
        --set drive.start_time_s=0 --set drive.ramp_time_s=0.002 --set analysis.settling_time_s=0.003
        --set output.vtk_interval_s=0.005 --set 'pulp.probe_points_m=[0.1, 0.0, 0.045]')
"$bin" run "$case" --out "$tmp/ps1" --end-time 0.2 "${dslice[@]}" > /dev/null 2> "$tmp/ps.err" &&
  mpi run "$case" --out "$tmp/ps2" --end-time 0.2 "${dslice[@]}" > /dev/null 2>> "$tmp/ps.err" &&
  "$bin" run "$wcase" --out "$tmp/pw1" --end-time 0.01 "${wslice[@]}" > /dev/null 2>> "$tmp/ps.err" &&
  mpi run "$wcase" --out "$tmp/pw2" --end-time 0.01 "${wslice[@]}" > /dev/null 2>> "$tmp/ps.err" ||
  fail "periodic slices: $(cat "$tmp/ps.err")"
/usr/bin/python3 - "$tmp" <<'PY' || fail "periodic slices: 2 ranks differ from 1"
import csv, json, os, sys
t = sys.argv[1]
for one, two, key in (("ps1", "ps2", "torque.csv"), ("pw1", "pw2", "torque_full.csv")):
    a = json.load(open(os.path.join(t, one, "summary.json")))
    b = json.load(open(os.path.join(t, two, "summary.json")))
    assert b["ranks"] == 2 and b["completed"] is True and min(b["rank_balls"]) > 0
    assert sum(b["rank_balls"]) == b["balls"] == a["balls"], (b["rank_balls"], a["balls"])
    if one == "pw1":
        assert sum(b["rank_pulp_particles"]) == b["pulp_particles"] == a["pulp_particles"]
        assert b["pulp_leaked"] == 0 and b["pulp_inside_balls"] == 0
    ta = list(csv.reader(open(os.path.join(t, one, key))))[1:]
    tb = list(csv.reader(open(os.path.join(t, two, key))))[1:]
    assert len(ta) == len(tb) > 10
    for ra, rb in zip(ta, tb):
        x, y = float(ra[2]), float(rb[2])
        assert ra[0] == rb[0] and abs(x - y) <= 1e-9 * (abs(x) + 1e-3), (one, ra, rb)
PY
mpi run "$src/cases/sala/dry-elastic.toml" --out "$tmp/pfe" "${slice[@]}" --set mill.length_m=0.09 \
  > /dev/null 2> "$tmp/pfe.err"
code=$?
[[ $code -eq 2 ]] || fail "a periodic slice on the FE lining on 2 ranks: exit code $code, expected 2"
grep -q "mill.axial_boundary" "$tmp/pfe.err" || fail "periodic FE on ranks: $(cat "$tmp/pfe.err")"

# Commands that are not spread are refused, not run twice into the same files.
mpi verify "$src/cases/verification/sph-dam-break-2d.toml" --out "$tmp/verify" > /dev/null 2> "$tmp/verify.err"
code=$?
[[ $code -eq 2 ]] || fail "verify on 2 ranks: exit code $code, expected 2"
grep -q "mpirun = 2 ranks: expected one rank for this command" "$tmp/verify.err" ||
  fail "verify on 2 ranks: message: $(cat "$tmp/verify.err")"
echo "2 ranks: the dry mill equals 1 rank to round-off, the wet mill to round-off amplified by the charge, balls and pulp conserved, one set of files, exact resumes"
