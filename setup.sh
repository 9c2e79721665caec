#!/usr/bin/env bash
# Set-up on Debian 12 (as root): installs the packages granrheo needs when they are missing,
# then configures and builds in Release under build/. Idempotent; quick when already done.
#   bash setup.sh                 # libraries, compiler, OpenMPI (sweeps over ranks), Python plotting,
#                                 # the Python module (import granrheo from /usr/bin/python3)
#   bash setup.sh --with-lammps   # also LAMMPS, for the benchmark comparison
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")"

packages=(build-essential cmake git libeigen3-dev libsundials-dev libboost-graph-dev
          libhdf5-dev catch2 libtomlplusplus-dev libcli11-dev python3 python3-h5py
          python3-matplotlib python3-numpy openmpi-bin libopenmpi-dev libsiconos-numerics-dev
          python3-dev pybind11-dev python3-pytest)
[[ "${1:-}" == "--with-lammps" ]] && packages+=(lammps)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

mkdir -p build
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release > build/configure.log 2>&1 ||
  { cat build/configure.log; exit 1; }
cmake --build build -j"$(nproc)"

# `import granrheo` for Debian's python3: a .pth file in its site-packages names build/python.
if [[ -d build/python/granrheo ]]; then
  site=$(/usr/bin/python3 -c 'import site; print(site.getsitepackages()[0])')
  mkdir -p "$site"
  echo "$PWD/build/python" > "$site/granrheo.pth"
fi
