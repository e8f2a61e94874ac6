#!/usr/bin/env bash
# Installs every Debian package millsim needs to build, test, benchmark and plot.
# Safe to run repeatedly: only missing packages are installed.
set -euo pipefail
packages=(
  build-essential cmake ninja-build pkg-config clang-format
  libeigen3-dev libtomlplusplus-dev libcli11-dev libfmt-dev libspdlog-dev nlohmann-json3-dev
  zlib1g-dev
  libopenmpi-dev openmpi-bin  # mpirun -np N millsim run (docs/parallel.md)
  libgtest-dev libgmock-dev googletest libbenchmark-dev
  python3-numpy python3-matplotlib
  # Sanitizer and fuzz builds (scripts/sanitize.sh): clang, its sanitizer and libFuzzer runtimes,
  # LLVM libomp with the Archer tool for ThreadSanitizer, llvm-symbolizer for readable reports.
  clang-14 libclang-rt-14-dev libomp-14-dev llvm-14
)
if [[ "${MILLSIM_WITH_PEERS:-0}" == "1" ]]; then
  packages+=(liggghts calculix-ccx python3-pysph time)  # bench/liggghts (GNU time too), bench/calculix, bench/pysph
fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  SUDO=""
  if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
echo "setup: all dependencies present"
