#!/usr/bin/env bash
# The SPH verification cases (cases/verification/sph-*.toml, run by tests/verification/sph_*_test.cpp)
# at a finer resolution than CI runs them: MILLSIM_SPH_REFINE=k sets verification.refine = k, which
# divides every case's particle spacing by k (default here 2). One case alone:
# millsim verify cases/verification/FILE.toml --set verification.refine=k.
# The gates are the same; the runs take about k³ (2-D) to k⁴ (3-D) times longer than in CI
# (k = 2: a few minutes on two cores). Builds the release verification executable if needed.
#   bash scripts/sph_verification_fine.sh        # k = 2
#   bash scripts/sph_verification_fine.sh 3      # k = 3
#   MILLSIM_SPH_FILTER='SphDamBreak.*' bash scripts/sph_verification_fine.sh 2
set -euo pipefail
cd "$(dirname "$0")/.."
k="${1:-2}"
cmake --preset release -DMILLSIM_BUILD_VERIFICATION=ON >/dev/null
cmake --build build/release --target verification
export OMP_WAIT_POLICY=passive
MILLSIM_SPH_REFINE="$k" ./build/release/tests/verification \
  --gtest_filter="${MILLSIM_SPH_FILTER:-Sph*}"
