#!/usr/bin/env bash
# Caches a `millsim wear-cycle` folder for docs/validation.md (tools/validation_wear.py) in
# validation/wear/sala/: the cycle tables, the bars' sections (tools/plot_wear.py writes
# sections.csv), each cycle's torque.csv, wear.csv and summary.json, and the first cycle's
# wear_map.csv; what the liner STL files and VTK frames would take hundreds of MB for.
#
#   bash scripts/cache_wear.sh WEAR_CYCLE_DIR "COMMAND THAT MADE IT"
set -euo pipefail
src=${1:?usage: cache_wear.sh WEAR_CYCLE_DIR COMMAND}
command=${2:?usage: cache_wear.sh WEAR_CYCLE_DIR COMMAND}
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
dst="$root/validation/wear/sala"
py=/usr/bin/python3
"$py" "$root/tools/plot_wear.py" "$src" --out "$src" >/dev/null  # writes sections.csv
rm -rf "$dst"
mkdir -p "$dst"
cp "$src"/cycles.csv "$src"/lifter_profiles.csv "$src"/sections.csv "$dst"/
for d in "$src"/cycle_*/; do
  name=$(basename "$d")
  [[ -f "$d/summary.json" ]] || continue
  mkdir -p "$dst/$name"
  cp "$d"/torque.csv "$d"/wear.csv "$d"/summary.json "$dst/$name"/
done
cp "$src"/cycle_00/wear_map.csv "$dst"/cycle_00/
# The command that made it, for the report.
"$py" -c 'import json, sys; json.dump({"command": sys.argv[2]}, open(sys.argv[1], "w"), indent=2)' \
  "$dst/cycles.json" "$command"
