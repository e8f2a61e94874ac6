#!/usr/bin/env bash
# Runs the reference cases (tests/reference/cases.txt) with a millsim binary and compares their
# outputs with the stored references (tests/reference/<case>/): every file byte for byte (the VTK
# files and files over 256 KB by SHA-256), summary.json in every key but the timings. A refactoring must keep them all.
#
#   bash scripts/compare_reference.sh [--threads N] [--only NAME] [--set KEY=VALUE]... [--update]
#                                     [BINARY]
#
# BINARY defaults to build/release/millsim. --threads runs every case on N OpenMP threads (the
# results do not depend on it). --update writes the references from BINARY instead of comparing
# (only for a change that is meant to alter results: say so in the commit). Exit code 1 when any
# case differs. --set adds a key to every run (a key added since the references, at the setting
# that keeps the old behaviour): the outputs must then be the same but for scenario.toml and
# scenario_hash.
set -uo pipefail
cd "$(dirname "$0")/.."
threads=1 only="" update=0 bin=build/release/millsim
sets=() other=()
while (($#)); do
  case "$1" in
    --threads) threads="$2"; shift 2 ;;
    --set) sets+=(--set "$2"); other=(--other-scenario); shift 2 ;;
    --only) only="$2"; shift 2 ;;
    --update) update=1; shift ;;
    *) bin="$1"; shift ;;
  esac
done
[[ -x "$bin" ]] || { echo "compare_reference: no millsim binary at $bin"; exit 2; }
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_WAIT_POLICY=passive
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
failed=0
while IFS='|' read -r name ranks args; do
  name=$(echo "$name" | xargs); ranks=$(echo "$ranks" | xargs)
  [[ -z "$name" || "$name" == \#* ]] && continue
  [[ -n "$only" && "$name" != "$only" ]] && continue
  out="$tmp/$name"
  start=$(date +%s)
  # shellcheck disable=SC2086
  if ((ranks > 1)); then
    OMP_NUM_THREADS=$threads mpirun -np "$ranks" --oversubscribe "$bin" run $args "${sets[@]}" --threads "$threads" \
      --out "$out" --quiet >"$tmp/$name.log" 2>&1
  else
    OMP_NUM_THREADS=$threads "$bin" run $args "${sets[@]}" --threads "$threads" --out "$out" --quiet \
      >"$tmp/$name.log" 2>&1
  fi
  rc=$?
  secs=$(($(date +%s) - start))
  if ((rc != 0)); then
    echo "FAIL $name: the run failed (exit $rc, ${secs} s):"; tail -5 "$tmp/$name.log"; failed=1; continue
  fi
  ref="tests/reference/$name"
  if ((update)); then
    rm -rf "$ref"; mkdir -p "$ref"
    /usr/bin/python3 - "$out" "$ref" <<'PY'
import os, shutil, sys
sys.path.insert(0, "tools")
import compare_runs as c
out, ref = sys.argv[1], sys.argv[2]
large = c.large_files(out)
for n in sorted(os.listdir(out)):
    if os.path.isfile(os.path.join(out, n)) and not c.skipped(n) and n not in large:
        shutil.copy(os.path.join(out, n), os.path.join(ref, n))
open(os.path.join(ref, "large.sha256"), "w").write(c.large_hashes(out))
PY
    echo "updated $name (${secs} s)"
  elif /usr/bin/python3 tools/compare_runs.py "${other[@]}" "$ref" "$out"; then
    echo "ok   $name (${secs} s, $threads thread(s), $ranks rank(s))"
  else
    echo "FAIL $name: outputs differ from $ref"; failed=1
  fi
done < tests/reference/cases.txt
exit $failed
