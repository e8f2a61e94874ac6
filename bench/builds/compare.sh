#!/usr/bin/env bash
# Two builds of millsim side by side on the same machine, in one run: the DEM step (the dry mill)
# and the SPH step (the water-only mill) at 1 and 2 threads, the two binaries alternating so that
# a change of the machine's load affects both alike. Prints the median throughput of each and the
# ratio new / old (a refactoring keeps it within 3 %).
#
#   bash bench/builds/compare.sh OLD_MILLSIM NEW_MILLSIM [REPETITIONS]   (default 5)
set -euo pipefail
cd "$(dirname "$0")/../.."
old="${1:?usage: compare.sh OLD_MILLSIM NEW_MILLSIM [REPETITIONS]}" new="${2:?}" reps="${3:-5}"
export OMP_WAIT_POLICY=passive
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
# name | summary key | arguments: runs long enough for the steady per-step cost to dominate.
cases=(
  "dem|ball_steps_per_s|cases/sala/dry.toml --end-time 0.6 --set drive.start_time_s=0.2 --set drive.ramp_time_s=0.1 --set analysis.settling_time_s=0.35 --set output.vtk_interval_s=0"
  "sph|pulp_particle_steps_per_s|cases/sala/water-only.toml --end-time 0.06 --set drive.start_time_s=0.01 --set drive.ramp_time_s=0.01 --set analysis.settling_time_s=0.03 --set output.vtk_interval_s=0"
)
median() { sort -g | awk '{a[NR]=$1} END {print (NR%2) ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2}'; }
printf "%-4s %-7s %14s %14s %8s\n" part threads old new new/old
for c in "${cases[@]}"; do
  IFS='|' read -r name key args <<<"$c"
  for threads in 1 2; do
    : >"$tmp/old" ; : >"$tmp/new"
    for ((r = 0; r < reps; ++r)); do
      for which in old new; do
        bin=$old; [[ $which == new ]] && bin=$new
        # shellcheck disable=SC2086
        OMP_NUM_THREADS=$threads "$bin" run $args --threads "$threads" --out "$tmp/run" --quiet >/dev/null 2>&1
        /usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))[sys.argv[2]])" \
          "$tmp/run/summary.json" "$key" >>"$tmp/$which"
      done
    done
    o=$(median <"$tmp/old"); n=$(median <"$tmp/new")
    printf "%-4s %-7s %14.4g %14.4g %8.3f\n" "$name" "$threads" "$o" "$n" "$(awk -v a="$o" -v b="$n" 'BEGIN {print b / a}')"
  done
done
