#!/usr/bin/env bash
# Finnie wear of millsim and LIGGGHTS 3.8 on the same mill, from the same settled state, over the
# same steps (default: one revolution): worn volume on the lifters, the shell and the end walls,
# and profiles along the lifters' leading faces and over the shell angle.
#
#   bench/liggghts/wear_compare.sh [OUT_DIR]          (default OUT_DIR: build/liggghts-wear)
#
# Steps:
#   1. millsim_export_liggghts export (as compare.sh), or with REUSE_EXPORT=1 the export in OUT_DIR.
#   2. LIGGGHTS serial, mill.in -var wear finnie: per-triangle wear dumps in OUT_DIR/liggghts_wear_np1
#      (END_WALLS=end_walls: millsim's ring mesh instead of the fans, in liggghts_wear_fine_np1).
#   3. millsim_export_liggghts run with MILLSIM_WEAR_ARGS (the same Finnie form and k): wear_map.csv,
#      wear.csv (and with WEAR_DUMP_STEPS wear_series.csv) in OUT_DIR/millsim_wear.
#   4. wear_report.py: totals, ratios, profiles (wear_comparison.json, wear_*.png in OUT_DIR).
#      For a profile along the lifters' faces, divide them: SETS="mill.lifters.facet_size_m=0.002".
# If step 3 fails or writes no wear_map.csv, the report covers LIGGGHTS only and the script exits
# with status 1.
#
# Environment (defaults in brackets):
#   CASE [cases/sala/dry.toml]   SETS ["": extra "--set key=value" arguments for the scenario]
#   EXPORT_TIME [scenario's analysis.settling_time_s]   SETTLE_THREADS [1]   FAN_TRIANGLES [24]
#   RUN_TIME [one revolution, 60 / export.json speed_rpm]   K_FINNIE [6.0e-11, 1/Pa]
#   WEAR_DUMP_STEPS [0: LIGGGHTS dumps the wear at the start and the end only; N: also every N steps,
#                    and millsim writes its cumulative totals every N steps to wear_series.csv]
#   END_WALLS [end_walls_fan | end_walls]   REUSE_EXPORT [0]: 1 keeps an export in OUT_DIR
#   RUN_LIGGGHTS [1]   RUN_MILLSIM [1]: 0 skips that side (and reuses its earlier output)
#   MILLSIM_THREADS [1]   MILLSIM_WEAR_ARGS ["--set wear.model=finnie --set wear.finnie_form=liggghts
#                    --set wear.finnie_coefficient_per_Pa=$K_FINNIE", on top of the export's scenario]
#   MILLSIM_EDGES [liggghts: millsim books a contact on a lifter's edge on the triangle LIGGGHTS
#                  gives it (--wear-edges-as-liggghts), so faces compare | millsim: its own choice]
#   BUILD_DIR [build/release]   LIGGGHTS [liggghts]   LIGGGHTS_ARGS [""]: extra -var settings
set -euo pipefail
trap 'echo "wear_compare.sh: stopped at line $LINENO (exit status $?)" >&2' ERR
trap 'echo "wear_compare.sh: interrupted" >&2; exit 130' INT TERM

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
HERE="$ROOT/bench/liggghts"
OUT=${1:-$ROOT/build/liggghts-wear}
CASE=${CASE:-$ROOT/cases/sala/dry.toml}
SETS=${SETS:-}
EXPORT_TIME=${EXPORT_TIME:-}
SETTLE_THREADS=${SETTLE_THREADS:-1}
FAN_TRIANGLES=${FAN_TRIANGLES:-24}
RUN_TIME=${RUN_TIME:-}
K_FINNIE=${K_FINNIE:-6.0e-11}
WEAR_DUMP_STEPS=${WEAR_DUMP_STEPS:-0}
END_WALLS=${END_WALLS:-end_walls_fan}
REUSE_EXPORT=${REUSE_EXPORT:-0}
RUN_LIGGGHTS=${RUN_LIGGGHTS:-1}
RUN_MILLSIM=${RUN_MILLSIM:-1}
BUILD_DIR=${BUILD_DIR:-$ROOT/build/release}
LIGGGHTS=${LIGGGHTS:-liggghts}
LIGGGHTS_ARGS=${LIGGGHTS_ARGS:-}
MILLSIM_THREADS=${MILLSIM_THREADS:-1}
MILLSIM_EDGES=${MILLSIM_EDGES:-liggghts}
MILLSIM_WEAR_ARGS=${MILLSIM_WEAR_ARGS:---set wear.model=finnie --set wear.finnie_form=liggghts --set wear.finnie_coefficient_per_Pa=$K_FINNIE}
PY=/usr/bin/python3   # the first python3 on PATH may lack numpy
EXPORTER="$BUILD_DIR/bench/millsim_export_liggghts"

die() { echo "wear_compare.sh: $*" >&2; exit 1; }
"$PY" -c "import numpy, matplotlib" 2>/dev/null ||
  die "$PY lacks numpy or matplotlib: apt-get install -y python3-numpy python3-matplotlib"
[[ "$RUN_LIGGGHTS" != "1" ]] || command -v "$LIGGGHTS" >/dev/null ||
  die "LIGGGHTS not found: apt-get install -y liggghts (or MILLSIM_WITH_PEERS=1 scripts/setup.sh)"
[[ "$RUN_LIGGGHTS" != "1" ]] || [[ -x /usr/bin/time ]] || die "/usr/bin/time (GNU time) is needed: apt-get install -y time"
[[ "$END_WALLS" == end_walls_fan || "$END_WALLS" == end_walls ]] || die "END_WALLS must be end_walls_fan or end_walls"
[[ "$MILLSIM_EDGES" == liggghts || "$MILLSIM_EDGES" == millsim ]] || die "MILLSIM_EDGES must be liggghts or millsim"
edge_args=()
[[ "$MILLSIM_EDGES" == liggghts ]] && edge_args=(--wear-edges-as-liggghts)
need_exporter() {
  [[ -x "$EXPORTER" ]] && return
  cmake --build "$BUILD_DIR" --target millsim_export_liggghts >/dev/null ||
    die "cannot build millsim_export_liggghts in $BUILD_DIR (cmake --preset release first)"
}

mkdir -p "$OUT"
set_args=()
for s in $SETS; do set_args+=(--set "$s"); done

if [[ "$REUSE_EXPORT" == "1" && -f "$OUT/export.json" ]]; then
  echo "== export: reusing $OUT/export.json"
else
  need_exporter
  echo "== export: settle $(basename "$CASE") (SETTLE_THREADS=$SETTLE_THREADS)"
  "$EXPORTER" export "$CASE" --out "$OUT" "${set_args[@]}" \
    ${EXPORT_TIME:+--export-time "$EXPORT_TIME"} ${RUN_TIME:+--run-time "$RUN_TIME"} \
    --threads "$SETTLE_THREADS" --fan-triangles "$FAN_TRIANGLES"
fi

# Steps of RUN_TIME, by default one revolution at the scenario's speed.
steps=$("$PY" -c "
import json; i = json.load(open('$OUT/export.json'))
t = float('$RUN_TIME') if '$RUN_TIME' else 60.0 / i['speed_rpm']
print(round(t / i['dt_s']))")
echo "== $steps steps ($("$PY" -c "import json; i = json.load(open('$OUT/export.json')); print(f\"{$steps * i['dt_s']:.4f} s, {$steps * i['dt_s'] * i['speed_rpm'] / 60:.3f} revolutions\")")), k_finnie $K_FINNIE 1/Pa"

LIG_DIR="$OUT/liggghts_wear_np1"
[[ "$END_WALLS" == end_walls ]] && LIG_DIR="$OUT/liggghts_wear_fine_np1"
if [[ "$RUN_LIGGGHTS" == "1" ]]; then
  echo "== LIGGGHTS serial, wear finnie, end walls $END_WALLS -> $LIG_DIR"
  rm -rf "$LIG_DIR"
  mkdir -p "$LIG_DIR"
  # shellcheck disable=SC2086  # LIGGGHTS_ARGS is a list of words
  /usr/bin/time -f "%e %U %S" -o "$LIG_DIR/time.txt" "$LIGGGHTS" -in "$HERE/mill.in" \
    -var dir "$OUT" -var out "$LIG_DIR" -var steps "$steps" -var end_walls "$END_WALLS" \
    -var wear finnie -var k_finnie "$K_FINNIE" -var wear_dump_steps "$WEAR_DUMP_STEPS" $LIGGGHTS_ARGS \
    -log "$LIG_DIR/log.liggghts" >"$LIG_DIR/screen.txt" 2>&1 ||
    die "LIGGGHTS failed, see $LIG_DIR/screen.txt"
  grep "Loop time" "$LIG_DIR/log.liggghts"
fi

MS_DIR="$OUT/millsim_wear"
ms_ok=1
if [[ "$RUN_MILLSIM" == "1" ]]; then
  need_exporter
  echo "== millsim $MILLSIM_THREADS thread(s): run $MILLSIM_WEAR_ARGS, edges as $MILLSIM_EDGES -> $MS_DIR"
  rm -f "$MS_DIR/wear_map.csv" "$MS_DIR/wear_series.csv"
  mkdir -p "$MS_DIR"
  # shellcheck disable=SC2086  # MILLSIM_WEAR_ARGS is a list of words
  if ! "$EXPORTER" run "$OUT" --threads "$MILLSIM_THREADS" --steps "$steps" --out "$MS_DIR" \
    --wear-series-steps "$WEAR_DUMP_STEPS" "${edge_args[@]}" $MILLSIM_WEAR_ARGS 2>&1 |
    tee "$MS_DIR/screen.txt"; then
    ms_ok=0
  fi
fi
if [[ ! -f "$MS_DIR/wear_map.csv" ]]; then
  ms_ok=0
fi

echo "== report"
"$PY" "$HERE/wear_report.py" "$OUT" --liggghts "$LIG_DIR" --millsim "$MS_DIR" \
  --json "$OUT/wear_comparison.json" --plots "$OUT/wear"
echo "outputs: $OUT/wear_comparison.json, $OUT/wear_lifter_profile.png, $OUT/wear_lifter_section.png," \
  "$OUT/wear_shell_angle.png"
if [[ "$ms_ok" != "1" ]]; then
  die "the millsim run ($EXPORTER run ... $MILLSIM_WEAR_ARGS) did not write $MS_DIR/wear_map.csv" \
    "(see $MS_DIR/screen.txt): the report above is LIGGGHTS only"
fi
