#!/usr/bin/env bash
# Liner wear from the command line: bad wear input refused with exit code 2 and the key named; a
# two-cycle wear evolution of a short SALA slice (tables, worn liner STL, VTK series, resume); an
# acceleration that would wear away more than the allowed share of a lifter refused, naming it.
set -u
bin="$1"; src="$2"
case_file="$src/cases/sala/wear.toml"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
export OMP_NUM_THREADS=1 OMP_WAIT_POLICY=passive

# refused KEY FRAGMENT ARGS... : exits 2, one line naming KEY and FRAGMENT.
refused() {
  local key="$1" fragment="$2"; shift 2
  timeout 120 "$bin" "$@" >"$tmp/out" 2>"$tmp/err"
  local rc=$?
  [[ $rc -eq 2 ]] || fail "exit code $rc (expected 2) for: $* ; stderr: $(cat "$tmp/err")"
  grep -qF -- "$key" "$tmp/err" || fail "message does not name $key for: $* ; $(cat "$tmp/err")"
  grep -qF -- "$fragment" "$tmp/err" || fail "message lacks '$fragment' for: $* ; $(cat "$tmp/err")"
}
refused wear.archard_coefficient "(0, 1]" run "$case_file" --quiet --out "$tmp/r1" \
  --set wear.archard_coefficient=-1e-4
refused wear.hardness_Pa "(0, 1e+12]" run "$case_file" --quiet --out "$tmp/r2" \
  --set wear.hardness_Pa=0
refused wear.model '"archard", "finnie"' run "$case_file" --quiet --out "$tmp/r3" \
  --set 'wear.model="oxford"'
refused wear.model "the cycles need a wear law" wear-cycle "$case_file" --cycles 1 \
  --acceleration 1e8 --out "$tmp/c0" --set 'wear.model="none"'

# A SALA slice 0.05 m long (about 150 balls), 0.05 s of wear after a short start: short enough for
# the sanitizer build, where a ball-step costs about 25 times as much.
short=(--set mill.length_m=0.05 --set drive.start_time_s=0.05 --set drive.ramp_time_s=0.05
  --set analysis.settling_time_s=0.15 --set run.end_time_s=0.2)
out="$tmp/cycles"
timeout 600 "$bin" wear-cycle "$case_file" --cycles 2 --acceleration 1e8 --out "$out" --quiet \
  --no-plots "${short[@]}" >"$tmp/out" 2>"$tmp/err" || fail "wear-cycle: $(cat "$tmp/err")"
for f in cycles.csv lifter_profiles.csv liner_life.pvd frames/liner_02.vtp cycle_00/wear.csv \
  cycle_01/wear_map.csv cycle_02/liner.stl; do
  [[ -s "$out/$f" ]] || fail "no $f"
done
[[ $(wc -l <"$out/cycles.csv") -eq 3 ]] || fail "cycles.csv: $(cat "$out/cycles.csv")"
# Three liners (unworn, after one and two cycles) of four lifters each.
[[ $(wc -l <"$out/lifter_profiles.csv") -eq 13 ]] || fail "lifter_profiles.csv: $(cat "$out/lifter_profiles.csv")"
# The worn liner differs from the unworn one, and wear.csv names the liner's lifter bars.
cmp -s "$out/cycle_00/liner.stl" "$out/cycle_02/liner.stl" && fail "the liner did not recede"
grep -q '^liner,3,' "$out/cycle_00/wear.csv" || fail "wear.csv: $(cat "$out/cycle_00/wear.csv")"
# Run again: both cycles are kept, none rerun.
timeout 60 "$bin" wear-cycle "$case_file" --cycles 2 --acceleration 1e8 --out "$out" --no-plots \
  "${short[@]}" >"$tmp/out" 2>"$tmp/err" || fail "rerun: $(cat "$tmp/err")"
[[ $(grep -c "done, kept" "$tmp/err") -eq 2 ]] || fail "rerun did not keep the cycles: $(cat "$tmp/err")"
# Another acceleration in the same folder, and one that wears a lifter away in one cycle.
refused --acceleration "as the cycles already in" wear-cycle "$case_file" --cycles 3 \
  --acceleration 2e8 --out "$out" --no-plots "${short[@]}"
refused --acceleration "wear.max_lifter_fraction_per_cycle" wear-cycle "$case_file" --cycles 1 \
  --acceleration 1e13 --out "$tmp/fast" --quiet --no-plots "${short[@]}"
# The FE lining wears on its contact faces, its lifter bars apart, and the frames show it (a slice
# 0.06 m long: two elements along the axis).
fe="$tmp/fe"
timeout 300 "$bin" run "$src/cases/sala/dry-elastic.toml" --quiet --out "$fe" --end-time 0.05 \
  --set mill.length_m=0.06 --set drive.start_time_s=0.01 --set drive.ramp_time_s=0.01 --set analysis.settling_time_s=0.02 \
  --set output.vtk_interval_s=0.05 --set 'wear.model="archard"' >"$tmp/out" 2>"$tmp/err" ||
  fail "FE lining run: $(cat "$tmp/err")"
awk -F, '$1 == "fe_lining" && $2 == -1 && $5 > 0 { found = 1 } END { exit !found }' \
  "$fe/wear.csv" || fail "no wear on the FE lining: $(cat "$fe/wear.csv")"
grep -q '^fe_lining,3,' "$fe/wear.csv" || fail "FE lining bars: $(cat "$fe/wear.csv")"
[[ -s "$fe/vtk/wear_000001.vtp" ]] || fail "no wear frame of the FE lining"
echo "wear_cycle: ok"
