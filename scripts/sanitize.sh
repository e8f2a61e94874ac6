#!/usr/bin/env bash
# The sanitizer job of CI (docs/testing.md): builds with clang 14 and runs
#   asan: AddressSanitizer + UndefinedBehaviorSanitizer (-O1, assertions on, halt on the first
#         report) over the unit tests, the fuzz corpus replay and the command-line tests;
#   tsan: ThreadSanitizer over the unit tests on 2 OpenMP threads, with LLVM libomp and its Archer
#         tool so that OpenMP synchronisation is understood (see the tsan preset), plus a canary
#         that must show one real race and no false one.
# Only the library, the unit tests and what the jobs run are built (no benchmarks, no
# verification tests). Set MILLSIM_SANITIZERS="asan" (or "tsan") to run one job.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
for preset in ${MILLSIM_SANITIZERS:-asan tsan}; do
  start=$SECONDS
  cmake --preset "$preset" >/dev/null
  cmake --build --preset "$preset"
  ctest --preset "$preset"
  echo "sanitize: $preset passed in $((SECONDS - start)) s"
done
