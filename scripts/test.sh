#!/usr/bin/env bash
# Quick start 2: install what is missing, build with warnings as errors, run every test
# (unit, verification, command line). Set MILLSIM_TEST_LABEL to run one label only.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake --preset ci >/dev/null
cmake --build --preset ci
# Tests run two at a time; each uses one OpenMP thread unless it sets its own count, so the two
# cores are not oversubscribed (OpenMP barriers degrade badly when they are).
export OMP_NUM_THREADS=1 OMP_WAIT_POLICY=passive
ctest --preset ci ${MILLSIM_TEST_LABEL:+-L "$MILLSIM_TEST_LABEL"}
