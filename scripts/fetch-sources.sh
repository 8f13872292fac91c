#!/usr/bin/env bash
# Fetch and unpack Debian's source packages of LAMMPS and OpenFOAM into DEST (default build/deps/src),
# and make OpenFOAM's lnInclude/ link folders (what wmakeLnInclude does) for the libraries the
# solver compiles against. Idempotent: an unpacked tree is reused.
set -euo pipefail
DEST=${1:-build/deps/src}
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

LMP_DIR=$(fetch lammps)
FOAM_DIR=$(fetch openfoam)

# lnInclude for each OpenFOAM library the solver needs.
# (the include path of cmake/JkrflowOpenFOAM.cmake; keep the two lists together)
FOAM_LIBS=(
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

echo "LAMMPS_SOURCE_DIR=$LMP_DIR"
echo "OPENFOAM_SOURCE_DIR=$FOAM_DIR"
