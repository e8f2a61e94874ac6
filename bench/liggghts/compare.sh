#!/usr/bin/env bash
# Side-by-side run of millsim and LIGGGHTS 3.8 on the same mill, from the same settled state, on
# this machine: mean drive torque over whole revolutions and throughput (ball-steps per second).
#
#   bench/liggghts/compare.sh [OUT_DIR]          (default OUT_DIR: build/liggghts-compare)
#
# Steps (docs/performance.md explains the method):
#   1. millsim_export_liggghts export: settle the scenario to EXPORT_TIME (the charge at rest, the
#      ramp, steady rotation) and write STL meshes, balls.data and params.liggghts.
#   2. millsim at 1 thread and LIGGGHTS serial (1 MPI rank), back to back, each RUN_TIME seconds
#      from the exported state. LIGGGHTS meets the flat end walls as coarse fans (end_walls_fan,
#      FAN_TRIANGLES each: how its users mesh a disc; the fair comparison) and, with FINE=1, once
#      more as millsim's ring mesh (liggghts_fine_np*).
#   3. With PARALLEL=1: millsim at 2 threads and LIGGGHTS on 2 MPI ranks, PARALLEL_RUN_TIME each.
#   4. With REPEATS=N: N more short pairs (REPEAT_RUN_TIME) at 1 and, with PARALLEL=1, 2 cores,
#      alternating the codes, for throughput ratios less at the mercy of other load on the machine.
#   5. report.py: the same torque averaging for both codes, ratios.
#
# Environment (defaults in brackets):
#   CASE [cases/sala/dry.toml]   SETS ["": extra "--set key=value" arguments for the scenario]
#   EXPORT_TIME [scenario's analysis.settling_time_s, 1.5 s]   RUN_TIME [2.1 s: 2 revolutions]
#   SKIP_TIME [0.02 s, excluded after the export]   SAMPLE_STEPS [100]
#   SETTLE_THREADS [1]   PARALLEL [1]   PARALLEL_RUN_TIME [0.3 s]
#   REPEATS [0]   REPEAT_RUN_TIME [0.3 s]   FAN_TRIANGLES [24]   FINE [1]
#   REUSE_EXPORT [0]: 1 keeps an existing export in OUT_DIR (same CASE and SETS!)
#   MAIN [1]: 0 skips steps 2 and 3 (with REUSE_EXPORT=1: only the repeats and the report)
#   BUILD_DIR [build/release]   LIGGGHTS [liggghts]   MPIRUN [mpirun]
#   LIGGGHTS_ARGS [""]: extra -var settings for the deck, e.g. "-var rolling cdt"
#   OMP_WAIT_POLICY: passed through; on a loaded machine PASSIVE avoids threads spinning at
#   barriers while their partner waits for a core (see docs/performance.md).
set -euo pipefail
trap 'echo "compare.sh: stopped at line $LINENO (exit status $?)" >&2' ERR
trap 'echo "compare.sh: interrupted" >&2; exit 130' INT TERM

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
HERE="$ROOT/bench/liggghts"
OUT=${1:-$ROOT/build/liggghts-compare}
CASE=${CASE:-$ROOT/cases/sala/dry.toml}
SETS=${SETS:-}
EXPORT_TIME=${EXPORT_TIME:-}
RUN_TIME=${RUN_TIME:-2.1}
SKIP_TIME=${SKIP_TIME:-0.02}
SAMPLE_STEPS=${SAMPLE_STEPS:-100}
SETTLE_THREADS=${SETTLE_THREADS:-1}
PARALLEL=${PARALLEL:-1}
PARALLEL_RUN_TIME=${PARALLEL_RUN_TIME:-0.3}
REPEATS=${REPEATS:-0}
REPEAT_RUN_TIME=${REPEAT_RUN_TIME:-0.3}
REUSE_EXPORT=${REUSE_EXPORT:-0}
FAN_TRIANGLES=${FAN_TRIANGLES:-24}
FINE=${FINE:-1}
MAIN=${MAIN:-1}
BUILD_DIR=${BUILD_DIR:-$ROOT/build/release}
LIGGGHTS=${LIGGGHTS:-liggghts}
MPIRUN=${MPIRUN:-mpirun}
LIGGGHTS_ARGS=${LIGGGHTS_ARGS:-}
PY=/usr/bin/python3   # the first python3 on PATH may lack numpy
EXPORTER="$BUILD_DIR/bench/millsim_export_liggghts"

die() { echo "compare.sh: $*" >&2; exit 1; }
command -v "$LIGGGHTS" >/dev/null ||
  die "LIGGGHTS not found: apt-get install -y liggghts (or MILLSIM_WITH_PEERS=1 scripts/setup.sh)"
"$PY" -c "import numpy" 2>/dev/null || die "$PY lacks numpy: apt-get install -y python3-numpy"
[[ -x /usr/bin/time ]] || die "/usr/bin/time (GNU time) is needed: apt-get install -y time"
if [[ ! -x "$EXPORTER" ]]; then
  cmake --build "$BUILD_DIR" --target millsim_export_liggghts >/dev/null ||
    die "cannot build millsim_export_liggghts in $BUILD_DIR (cmake --preset release first)"
fi

mkdir -p "$OUT"
LOAD="$OUT/load.txt"
[[ "$MAIN" == "1" ]] && : >"$LOAD"
note_load() { echo "$1 $(cut -d' ' -f1-3 /proc/loadavg)" >>"$LOAD"; }

set_args=()
for s in $SETS; do set_args+=(--set "$s"); done

if [[ "$REUSE_EXPORT" == "1" && -f "$OUT/export.json" ]]; then
  echo "== export: reusing $OUT/export.json"
else
  echo "== export: settle $(basename "$CASE") (SETTLE_THREADS=$SETTLE_THREADS)"
  "$EXPORTER" export "$CASE" --out "$OUT" "${set_args[@]}" \
    ${EXPORT_TIME:+--export-time "$EXPORT_TIME"} --run-time "$RUN_TIME" \
    --sample-steps "$SAMPLE_STEPS" --threads "$SETTLE_THREADS" --fan-triangles "$FAN_TRIANGLES"
fi
steps_for() { "$PY" -c "import json,sys; i=json.load(open('$OUT/export.json')); print(round($1/i['dt_s']))"; }

run_millsim() {  # threads steps [folder]
  local dir=${3:-$OUT}
  note_load "${dir#"$OUT"}/millsim_t$1 start"
  "$EXPORTER" run "$OUT" --threads "$1" --steps "$2" --out "$dir"
  note_load "${dir#"$OUT"}/millsim_t$1 end"
}
run_liggghts() {  # ranks steps [folder [end-wall mesh: end_walls_fan | end_walls]]
  local walls=${4:-end_walls_fan}
  local dir=${3:-$OUT}/liggghts_np$1
  [[ "$walls" == end_walls ]] && dir=${3:-$OUT}/liggghts_fine_np$1
  mkdir -p "$dir"
  local launch=("$LIGGGHTS")
  if (($1 > 1)); then
    launch=(env OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 "$MPIRUN" --oversubscribe -np "$1" "$LIGGGHTS")
  fi
  note_load "${dir#"$OUT"} start"
  # shellcheck disable=SC2086  # LIGGGHTS_ARGS is a list of words
  /usr/bin/time -f "%e %U %S" -o "$dir/time.txt" "${launch[@]}" -in "$HERE/mill.in" \
    -var dir "$OUT" -var out "$dir" -var steps "$2" -var end_walls "$walls" $LIGGGHTS_ARGS \
    -log "$dir/log.liggghts" >"$dir/screen.txt" 2>&1 ||
    die "LIGGGHTS failed, see $dir/screen.txt"
  note_load "${dir#"$OUT"} end"
  grep "Loop time" "$dir/log.liggghts"
}

if [[ "$MAIN" == "1" ]]; then
  steps=$(steps_for "$RUN_TIME")
  echo "== 1 core: millsim 1 thread, then LIGGGHTS serial, $steps steps each ($RUN_TIME s)"
  run_millsim 1 "$steps"
  run_liggghts 1 "$steps"
  [[ "$FINE" == "1" ]] && run_liggghts 1 "$steps" "$OUT" end_walls

  if [[ "$PARALLEL" == "1" ]]; then
    psteps=$(steps_for "$PARALLEL_RUN_TIME")
    echo "== 2 cores: millsim 2 threads, then LIGGGHTS on 2 MPI ranks, $psteps steps each"
    run_millsim 2 "$psteps"
    run_liggghts 2 "$psteps"
    [[ "$FINE" == "1" ]] && run_liggghts 2 "$psteps" "$OUT" end_walls
  fi
fi

if ((REPEATS > 0)); then
  rsteps=$(steps_for "$REPEAT_RUN_TIME")
  cores=(1)
  [[ "$PARALLEL" == "1" ]] && cores=(1 2)
  for ((r = 1; r <= REPEATS; r++)); do
    for c in "${cores[@]}"; do
      echo "== repeat $r, $c core(s): $rsteps steps each, order $( ((r % 2)) && echo "millsim first" || echo "LIGGGHTS first")"
      if ((r % 2)); then
        run_millsim "$c" "$rsteps" "$OUT/repeat_$r"
        run_liggghts "$c" "$rsteps" "$OUT/repeat_$r"
      else
        run_liggghts "$c" "$rsteps" "$OUT/repeat_$r"
        run_millsim "$c" "$rsteps" "$OUT/repeat_$r"
      fi
    done
  done
fi

echo "== report"
"$PY" "$HERE/report.py" "$OUT" --skip "$SKIP_TIME" --json "$OUT/comparison.json"
echo "load averages (1, 5, 15 min) at the start and end of each run:"
sed 's/^/  /' "$LOAD"
