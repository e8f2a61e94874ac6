#!/usr/bin/env bash
# PySPH side of the 3-D dam-break SPH throughput benchmark.
#
#   bench/pysph/run.sh [RESULTS_FILE]
#
# Runs bench/pysph/dam_break_3d.py at OMP_NUM_THREADS=1 and 2 and appends one
# JSON line per run to RESULTS_FILE (default bench/pysph/results.jsonl).
# Environment knobs:
#   PYTHON              interpreter with Debian's python3-pysph (/usr/bin/python3)
#   BENCH_STEPS         timed steps per run (default 200)
#   WARMUP_STEPS        untimed steps before them (default 5)
#   THREADS             thread counts to run (default "1 2")
#   PYSPH_BENCH_VARIANTS=1  also run, at the largest thread count and
#                       VARIANT_STEPS (default 50) steps, EPECIntegrator
#                       (2 RHS evaluations/step) and WCSPH without delta-SPH.
# Needs: apt-get install python3-pysph  (pulls cython3, python3-compyle,
# python3-mako, build-essential, python3-all-dev).  Generated Cython code is
# built once into ~/.pysph/source and reused by later runs.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
results="${1:-$here/results.jsonl}"
python="${PYTHON:-/usr/bin/python3}"
steps="${BENCH_STEPS:-200}"
warmup="${WARMUP_STEPS:-5}"
threads="${THREADS:-1 2}"
variant_steps="${VARIANT_STEPS:-50}"

if ! "$python" -c 'import pysph, compyle' 2>/dev/null; then
    echo "run.sh: $python cannot import pysph; apt-get install -y python3-pysph" >&2
    exit 1
fi

mkdir -p "$(dirname "$results")"
outdir="$(mktemp -d /tmp/pysph_db3d.XXXXXX)"
trap 'rm -rf "$outdir"' EXIT

echo "nproc: $(nproc)" >&2
echo "uptime at start: $(uptime)" >&2

run_one() {  # run_one NTHREADS STEPS TAG [extra args...]
    local n="$1" s="$2" tag="$3"; shift 3
    echo "== PySPH dam break 3-D, OMP_NUM_THREADS=$n, $s steps, $tag" >&2
    OMP_NUM_THREADS="$n" OMP_WAIT_POLICY=passive \
        "$python" "$here/dam_break_3d.py" --openmp -q --disable-output \
        -d "$outdir/run" --warmup-steps "$warmup" --bench-steps "$s" \
        --result-tag "$tag" "$@" | tee -a "$results"
}

for n in $threads; do
    run_one "$n" "$steps" "default"
done

if [ "${PYSPH_BENCH_VARIANTS:-0}" = 1 ]; then
    nmax=$(printf '%s\n' $threads | sort -n | tail -1)
    run_one "$nmax" "$variant_steps" "variant:epec" --integrator epec
    run_one "$nmax" "$variant_steps" "variant:no-delta-sph" --no-delta-sph
fi

echo "uptime at end: $(uptime)" >&2
echo "results appended to $results" >&2
