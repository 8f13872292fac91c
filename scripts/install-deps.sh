#!/usr/bin/env bash
# Install the Debian packages jkrflow needs and enable deb-src for the source packages
# (LAMMPS, OpenFOAM headers). Idempotent: when everything is present it does nothing costly.
set -euo pipefail

PKGS=(
  build-essential cmake pkg-config dpkg-dev xz-utils curl
  openmpi-bin libopenmpi-dev libhdf5-openmpi-dev
  openfoam
  libgtest-dev
  python3-numpy python3-scipy python3-h5py python3-matplotlib python3-pytest python3-yaml
)

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi

missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

# deb-src entry derived from the machine's own deb entries (same mirror, suites, key).
SRC_LIST=/etc/apt/sources.list.d/jkrflow-src.sources
need_update=0
if [ ! -f "$SRC_LIST" ]; then
  if [ -f /etc/apt/sources.list.d/debian.sources ]; then
    # Copy every stanza of the deb822 file, turning 'Types: deb' into 'Types: deb-src'.
    sed -e 's/^Types:.*/Types: deb-src/' /etc/apt/sources.list.d/debian.sources | $SUDO tee "$SRC_LIST" >/dev/null
  elif [ -f /etc/apt/sources.list ]; then
    grep -E '^deb ' /etc/apt/sources.list | sed 's/^deb /deb-src /' | $SUDO tee /etc/apt/sources.list.d/jkrflow-src.list >/dev/null
    SRC_LIST=/etc/apt/sources.list.d/jkrflow-src.list
  else
    echo "install-deps: no Debian source list found (/etc/apt/sources.list.d/debian.sources or /etc/apt/sources.list)" >&2
    exit 1
  fi
  need_update=1
fi

if [ ${#missing[@]} -eq 0 ] && [ $need_update -eq 0 ]; then
  echo "install-deps: all packages present"
  exit 0
fi

export DEBIAN_FRONTEND=noninteractive
echo "install-deps: apt-get update"
$SUDO apt-get update -qq
if [ ${#missing[@]} -gt 0 ]; then
  echo "install-deps: installing ${missing[*]}"
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
echo "install-deps: done"
