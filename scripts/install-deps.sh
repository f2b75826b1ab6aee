#!/usr/bin/env bash
# Install what tumble needs from Debian 12's packages (as root), skipping what is already there.
set -euo pipefail
pkgs=(cmake gcc make pkg-config libc6-dev libhdf5-dev hdf5-tools libhwloc-dev libinih-dev
      python3 python3-numpy python3-matplotlib python3-h5py)
# --dev: also the checkers of .ci/run (scripts/sanitize.sh): clang with libFuzzer and LLVM's OpenMP
# with its ThreadSanitizer tool (Archer), cppcheck; and LAMMPS, the peer that ctest lammps_rolling
# compares the rolling part with (skipped without it)
if [ "${1:-}" = "--dev" ]; then pkgs+=(clang libclang-rt-14-dev libomp-dev cppcheck lammps); fi
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "install-deps: installing ${missing[*]}" >&2
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -q
  apt-get install -y -q --no-install-recommends "${missing[@]}"
fi
