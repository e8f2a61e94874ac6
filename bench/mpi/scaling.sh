#!/usr/bin/env bash
# Ranks against threads on this machine, the same run back to back: the dry SALA mill from t = 0
# to END_TIME on 1 rank × 1 thread, 1 rank × 2 threads (OpenMP) and 2 ranks × 1 thread (MPI
# slabs), repeated REPEATS times in alternating order. Prints the throughput (ball-steps per second
# of the whole run; with pulp also pulp particle-steps per second) of each, its ratio to 1 × 1, and
# checks that the three give the same mean torque: to 1e-9 for the dry mill (the slabs reproduce
# one rank's trajectories, docs/parallel.md), to TORQUE_TOL for the wet mill and the FE structure
# (the pulp's sums and the structure's node loads run in another order over ranks, and the charge
# amplifies the round-off). With the FE structure it also prints element-steps per second.
#
#   bash bench/mpi/scaling.sh [OUT_DIR]     (default build/mpi-scaling)
#   CASE=cases/sala/wet-quick.toml END_TIME=0.5 SETTLING=0.2 TORQUE_TOL=0.03 \
#     bash bench/mpi/scaling.sh build/mpi-scaling-wet      (the wet mill, docs/performance.md §8)
#   CASE=cases/sala/dry-elastic.toml END_TIME=0.7 SETTLING=0.5 TORQUE_TOL=0.05 \
#     bash bench/mpi/scaling.sh build/mpi-scaling-fe       (balls on the FE structure, §8)
#
# Environment: CASE [cases/sala/dry.toml], END_TIME [1.0 s: the charge settles, the drive ramps
# up, then 0.4 s at speed], SETTLING [0.65 s, analysis.settling_time_s], TORQUE_TOL [1e-9,
# relative], REPEATS [1], BUILD_DIR [build/release], SETS [extra --set arguments].
# Needs 2 idle cores: timings on a loaded machine mean nothing.
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
OUT=${1:-$ROOT/build/mpi-scaling}
CASE=${CASE:-$ROOT/cases/sala/dry.toml}
END_TIME=${END_TIME:-1.0}
SETTLING=${SETTLING:-0.65}
TORQUE_TOL=${TORQUE_TOL:-1e-9}
REPEATS=${REPEATS:-1}
BIN=${BUILD_DIR:-$ROOT/build/release}/millsim
read -r -a EXTRA <<< "${SETS:-}"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_WAIT_POLICY=passive
[[ -x $BIN ]] || { echo "scaling.sh: build first (cmake --preset release && ninja -C build/release)" >&2; exit 1; }
mkdir -p "$OUT"
common=(--quiet --end-time "$END_TIME" --set output.vtk_interval_s=0 --set output.torque_full_rate=false
        --set analysis.settling_time_s="$SETTLING" --set checkpoint.at_end=false "${EXTRA[@]}")
"$BIN" info "$CASE" --ranks 2 "${EXTRA[@]}" 2>/dev/null |
  grep -E "^(charge|pulp  |structure  |decomposition|load balance|pulp balance|structure balance)" || true
run() {  # name ranks threads
  local dir="$OUT/$1-$4"
  rm -rf "$dir"
  if [[ $2 -eq 1 ]]; then
    OMP_NUM_THREADS=$3 "$BIN" run "$CASE" --out "$dir" --threads "$3" "${common[@]}" > /dev/null
  else
    mpirun -np "$2" --oversubscribe -x OMP_NUM_THREADS=$3 -x OMP_WAIT_POLICY \
      "$BIN" run "$CASE" --out "$dir" --threads "$3" "${common[@]}" > /dev/null
  fi
}
for rep in $(seq 1 "$REPEATS"); do
  if (( rep % 2 )); then order=(r1t1 r1t2 r2t1); else order=(r2t1 r1t2 r1t1); fi
  for c in "${order[@]}"; do
    case $c in
      r1t1) run r1t1 1 1 "$rep" ;;
      r1t2) run r1t2 1 2 "$rep" ;;
      r2t1) run r2t1 2 1 "$rep" ;;
    esac
  done
done
/usr/bin/python3 - "$OUT" "$REPEATS" "$TORQUE_TOL" <<'PY'
import json, os, sys
out, reps, tol = sys.argv[1], int(sys.argv[2]), float(sys.argv[3])
names = {"r1t1": "1 rank x 1 thread", "r1t2": "1 rank x 2 threads", "r2t1": "2 ranks x 1 thread"}
rows = {}
for key in names:
    rows[key] = [json.load(open(os.path.join(out, f"{key}-{r}", "summary.json"))) for r in range(1, reps + 1)]
base = sum(s["ball_steps_per_s"] for s in rows["r1t1"]) / reps
torque = rows["r1t1"][0]["torque_mean_Nm"]
wet = "pulp_particle_steps_per_s" in rows["r1t1"][0]
fe = "element_steps_per_s" in rows["r1t1"][0]
print(f"{'configuration':22s} {'wall s':>8s} {'ball-steps/s':>13s} {'vs 1x1':>7s}"
      + (f" {'pulp steps/s':>13s}" if wet else "")
      + (f" {'element-steps/s':>15s}" if fe else "") + "  mean torque N m")
for key, label in names.items():
    rate = sum(s["ball_steps_per_s"] for s in rows[key]) / reps
    wall = sum(s["wall_time_s"] for s in rows[key]) / reps
    t = rows[key][0]["torque_mean_Nm"]
    pulp = (f" {sum(s['pulp_particle_steps_per_s'] for s in rows[key]) / reps:13.4g}"
            if wet else "")
    elements = (f" {sum(s['element_steps_per_s'] for s in rows[key]) / reps:15.4g}"
                if fe else "")
    print(f"{label:22s} {wall:8.1f} {rate:13.4g} {rate / base:7.3f}{pulp}{elements}  {t:.12g}")
    assert abs(t - torque) <= tol * abs(torque), (key, t, torque)
print(f"the mean torque is the same in all three (to {tol:g} relative)")
PY
