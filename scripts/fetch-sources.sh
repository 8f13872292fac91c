#!/usr/bin/env bash
# Fetch and unpack Debian's source packages of LAMMPS and OpenFOAM (or only the PACKAGEs named)
# into DEST (default build/deps/src), and make OpenFOAM's lnInclude/ link folders (what
# wmakeLnInclude does) for the libraries the solver compiles against. Idempotent: an unpacked tree
# is reused. Prints LAMMPS_SOURCE_DIR=... and OPENFOAM_SOURCE_DIR=... for what it fetched.
#   scripts/fetch-sources.sh [DEST [lammps] [openfoam]]
set -euo pipefail
DEST=${1:-build/deps/src}
shift || true
PACKAGES=("$@")
[ ${#PACKAGES[@]} -gt 0 ] || PACKAGES=(lammps openfoam)
for pkg in "${PACKAGES[@]}"; do
  case $pkg in lammps|openfoam) ;; *) echo "fetch-sources: unknown package '$pkg' (lammps or openfoam)" >&2; exit 1 ;; esac
done
mkdir -p "$DEST"
DEST=$(cd "$DEST" && pwd)

fetch() {  # fetch PACKAGE -> prints the unpacked directory
  local pkg=$1 dir dsc
  for dir in "$DEST/$pkg"-*/; do
    dir=${dir%/}
    [ -d "$dir" ] || continue
    if [ -f "$dir/.jkrflow-unpacked" ]; then echo "$dir"; return; fi
    rm -rf "$dir"   # left by an interrupted download or unpack
  done
  mkdir -p "$DEST/$pkg-dl"
  (cd "$DEST/$pkg-dl" && apt-get source --download-only -qq "$pkg" >/dev/null 2>&1) || {
    echo "fetch-sources: 'apt-get source $pkg' failed: is a deb-src entry configured? (scripts/install-deps.sh adds one)" >&2
    exit 1; }
  dsc=$(ls "$DEST/$pkg-dl"/*.dsc | head -1)
  (cd "$DEST/$pkg-dl" && dpkg-source --no-check -x "$(basename "$dsc")" unpacked >/dev/null)
  dir="$DEST/$(basename "$dsc" .dsc | tr '_' '-')"
  mv "$DEST/$pkg-dl/unpacked" "$dir"
  touch "$dir/.jkrflow-unpacked"
  rm -rf "$DEST/$pkg-dl"
  echo "$dir"
}

lninclude() {  # lninclude OPENFOAM_TREE: lnInclude for each OpenFOAM library the solver needs
  # (the include path of cmake/JkrflowOpenFOAM.cmake; keep the two lists together)
  local FOAM_DIR=$1 lib d
  local FOAM_LIBS=(
    OpenFOAM OSspecific/POSIX finiteVolume meshTools fvOptions sampling
    TurbulenceModels/turbulenceModels TurbulenceModels/incompressible transportModels/incompressible
  )
  for lib in "${FOAM_LIBS[@]}"; do
    d="$FOAM_DIR/src/$lib"
    [ -d "$d" ] || { echo "fetch-sources: OpenFOAM source has no src/$lib" >&2; exit 1; }
    [ -f "$d/lnInclude/.jkrflow-done" ] && continue
    rm -rf "$d/lnInclude" && mkdir -p "$d/lnInclude"
    # Link every header and template source below the library (skipping other lnInclude folders).
    find "$d" -path "$d/lnInclude" -prune -o -path '*/lnInclude' -prune -o \
         -type f \( -name '*.H' -o -name '*.C' -o -name '*.h' -o -name '*.hxx' \) -print |
    while read -r f; do ln -sf "$f" "$d/lnInclude/$(basename "$f")"; done
    touch "$d/lnInclude/.jkrflow-done"
  done
}

for pkg in "${PACKAGES[@]}"; do
  dir=$(fetch "$pkg")
  if [ "$pkg" = lammps ]; then echo "LAMMPS_SOURCE_DIR=$dir"
  else lninclude "$dir"; echo "OPENFOAM_SOURCE_DIR=$dir"; fi
done
