#!/usr/bin/env bash
# Copies the results of the studies run by `millsim sweep` into a cache that can be committed, so
# that the validation report (scripts/validation_report.sh) can be regenerated on another machine
# without running the studies again (they take hours). For each FROM/<study>/study.csv: study.csv,
# study.json and, per case, summary.json, torque.csv (100 Hz, for the statistical error of the mean),
# torque_by_angle.csv, scenario.toml, status.json and
# case.json; no checkpoints, time series or VTK. TO/<study> is replaced as a whole (written beside
# it first). A study cut short is cached with the cases it finished.
#
# --restore goes the other way, for a study that did not finish: each completed case of the cache
# TO/<study> that FROM/<study>/cases lacks is copied there (with its case.json, so that
# `millsim sweep` sees it done, provided its scenario is still the same, and runs only the rest).
#
# Usage: bash scripts/cache_studies.sh [--restore] [FROM] [TO]
#        (default runs/studies validation/studies)
set -uo pipefail
fail() { echo "cache_studies.sh: $*" >&2; exit 1; }
restore=0
if [[ ${1:-} == --restore ]]; then restore=1; shift; fi
from_root=${1:-runs/studies}
to_root=${2:-validation/studies}
shopt -s nullglob

if [[ $restore -eq 1 ]]; then
  [[ -d $to_root ]] || fail "no cache folder $to_root"
  restored=0
  for case_dir in "$to_root"/*/cases/*/; do
    [[ -f $case_dir/case.json ]] || continue  # cached before case.json was kept: cannot resume
    grep -q '"completed": *true' "$case_dir/summary.json" 2>/dev/null || continue
    name=$(basename "$case_dir")
    study=$(basename "$(dirname "$(dirname "$case_dir")")")
    dest=$from_root/$study/cases/$name
    [[ -e $dest ]] && continue
    mkdir -p "$dest" && cp "$case_dir"/* "$dest/" || fail "cannot write $dest"
    restored=$((restored + 1))
  done
  echo "cache_studies.sh: $restored completed case(s) restored from $to_root into $from_root"
  exit 0
fi
[[ -d $from_root ]] || fail "no folder $from_root (run a study first: millsim sweep STUDY.toml)"
found=0
for csv in "$from_root"/*/study.csv; do
  found=1
  from=$(dirname "$csv")
  to=$to_root/$(basename "$from")
  rm -rf "$to.new" && mkdir -p "$to.new/cases" || fail "cannot write $to.new"
  cp "$from/study.csv" "$to.new/" || fail "copying $from/study.csv failed"
  [[ ! -f $from/study.json ]] || cp "$from/study.json" "$to.new/" || fail "copying $from/study.json failed"
  for case_dir in "$from"/cases/*/; do
    name=$(basename "$case_dir")
    mkdir -p "$to.new/cases/$name" || fail "cannot write $to.new/cases/$name"
    for f in summary.json torque.csv torque_by_angle.csv scenario.toml status.json case.json; do
      [[ ! -f $case_dir$f ]] || cp "$case_dir$f" "$to.new/cases/$name/" || fail "copying $case_dir$f failed"
    done
  done
  rm -rf "$to" && mv "$to.new" "$to" || fail "cannot replace $to"
  echo "cache_studies.sh: $from -> $to ($(du -sh "$to" | cut -f1))"
done
[[ $found -eq 1 ]] || fail "no $from_root/<study>/study.csv"
