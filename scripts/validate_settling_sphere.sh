#!/usr/bin/env bash
# The settling-sphere validation of the pulp-ball (SPH-DEM) coupling (docs/theory.md sec. 14): ten
# Cate et al. (2002) case E1, terminal speed within 10 % of the measured 0.038 m/s, run with
# cases/verification/sph-dem-settling-fine.toml. Too slow for CI, which runs the Stokes-regime
# trend (cases/verification/sph-dem-settling.toml, tests/verification/sph_dem_test.cpp).
#   bash scripts/validate_settling_sphere.sh              # d = 6 dp (13 min on one core)
#   bash scripts/validate_settling_sphere.sh 7            # d = 7 dp (28 min on one core)
#   MILLSIM=build/settle/millsim OUT=/tmp/settle bash scripts/validate_settling_sphere.sh
# Prints the comparison and every check with its gate; DIR/verification.json holds the speed
# against time (series t_s, speed_m_s, gap_m). Exits 0 when all checks pass, 1 when one fails.
# Builds the release millsim if MILLSIM is not given. Threads: OMP_NUM_THREADS (default: all).
set -euo pipefail
cd "$(dirname "$0")/.."
spacings="${1:-6}"
if [[ -z "${MILLSIM:-}" ]]; then
  cmake --preset release >/dev/null
  cmake --build build/release --target millsim
  MILLSIM=build/release/millsim
fi
out="${OUT:-runs/validate-settling-d${spacings}}"
export OMP_WAIT_POLICY=passive
start=$(date +%s)
status=0
"$MILLSIM" verify cases/verification/sph-dem-settling-fine.toml \
  --set "verification.ball_spacings=${spacings}" --out "$out" || status=$?
echo "settling sphere, d = ${spacings} dp: $(( $(date +%s) - start )) s wall; ${out}/verification.json"
exit "$status"
