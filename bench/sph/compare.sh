#!/usr/bin/env bash
# Side-by-side SPH throughput, millsim against PySPH 1.0b1, on the 3-D dam break of
# bench/pysph/README.md (102 400 fluid particles), in one run on the same machine: for each
# thread count (1, 2) millsim, then PySPH, then millsim again, so that a change of machine load
# shows up as a difference between the two millsim runs. Writes the JSON lines to RESULTS
# (default bench/sph/results.jsonl) and prints the table of bench/pysph/report.py.
#
#   bash bench/sph/compare.sh [RESULTS]      (needs: MILLSIM_WITH_PEERS=1 bash scripts/setup.sh,
#                                             cmake --preset release && ninja -C build/release)
# Environment: STEPS (default 200), THREADS (default "1 2").
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
results="${1:-$root/bench/sph/results.jsonl}"
steps="${STEPS:-200}"
threads="${THREADS:-1 2}"
bin="$root/build/release/bench/millsim_sph_bench"
[[ -x "$bin" ]] || { echo "compare.sh: build $bin first (ninja -C build/release)" >&2; exit 1; }
echo "nproc $(nproc); $(uptime)" >&2
for n in $threads; do
  OMP_WAIT_POLICY=passive "$bin" --threads "$n" --steps "$steps" --tag default | tee -a "$results"
  THREADS="$n" BENCH_STEPS="$steps" bash "$root/bench/pysph/run.sh" "$results"
  OMP_WAIT_POLICY=passive "$bin" --threads "$n" --steps "$steps" --tag repeat | tee -a "$results"
done
echo "$(uptime)" >&2
/usr/bin/python3 "$root/bench/pysph/report.py" "$results"
