#!/usr/bin/env bash
# The periodic-slice validation of docs/validation.md (tools/validation_periodic.py), cached in
# validation/periodic/:
# - sala/: the SALA dry mill closed at 0.45 m and 0.9 m and as periodic slices of 0.1 m and 0.2 m,
#   10 s each (8 revolutions averaged after the case's 1.5 s); about 1 h 40 min of
#   one core in all, two runs at a time.
# - industrial/: cases/industrial/ball-mill-slice.toml, 16 s; about an hour on 2 cores.
# Each run's summary.json, scenario.toml and torque.csv are kept (the industrial run also the
# balls' last positions, for the picture of its charge); frames and checkpoints are not.
#
#   bash scripts/validate_periodic.sh [sala|industrial|all] [RUN_DIR]   (default: all, /tmp/periodic)
set -euo pipefail
what=${1:-all}
runs=${2:-/tmp/periodic}
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bin="$root/build/release/millsim"
[[ -x "$bin" ]] || { echo "build the release binary first: cmake --preset release && cmake --build --preset release"; exit 1; }
export OMP_WAIT_POLICY=passive
mkdir -p "$runs"
keep() {  # run folder, cache folder
  mkdir -p "$2"
  cp "$1"/summary.json "$1"/scenario.toml "$1"/torque.csv "$2"/
}
slice=(--set mill.axial_boundary=periodic --set mill.end_walls=false)
if [[ $what == sala || $what == all ]]; then
  common=(run "$root/cases/sala/dry.toml" --set run.end_time_s=10.0 --quiet)
  (OMP_NUM_THREADS=1 "$bin" "${common[@]}" --out "$runs/closed_045" >/dev/null &&
   OMP_NUM_THREADS=1 "$bin" "${common[@]}" --out "$runs/periodic_010" "${slice[@]}" --set mill.length_m=0.1 >/dev/null &&
   OMP_NUM_THREADS=1 "$bin" "${common[@]}" --out "$runs/periodic_020" "${slice[@]}" --set mill.length_m=0.2 >/dev/null) &
  OMP_NUM_THREADS=1 "$bin" "${common[@]}" --out "$runs/closed_090" --set mill.length_m=0.9 >/dev/null
  wait
  for r in closed_045 closed_090 periodic_010 periodic_020; do keep "$runs/$r" "$root/validation/periodic/sala/$r"; done
fi
if [[ $what == industrial || $what == all ]]; then
  OMP_NUM_THREADS=2 "$bin" run "$root/cases/industrial/ball-mill-slice.toml" --out "$runs/industrial" --quiet >/dev/null
  keep "$runs/industrial" "$root/validation/periodic/industrial"
  /usr/bin/python3 "$root/tools/validation_periodic.py" --last-frame "$runs/industrial" \
    "$root/validation/periodic/industrial/balls_last.csv"
fi
echo "cached in $root/validation/periodic; now: bash scripts/validation_report.sh"
