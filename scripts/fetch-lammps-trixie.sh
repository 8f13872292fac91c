#!/usr/bin/env bash
# Fetch and unpack Debian 13's (trixie) LAMMPS source package, LAMMPS 4 Feb 2025, into DEST
# (default build/deps/src), for building the plugin against current LAMMPS beside Debian 12's.
# The machine's own apt setup is left as it is: the trixie source index goes to a private apt state
# folder under DEST. The package's .dsc is not served (404), so the orig and debian tarballs are
# fetched by the URLs and checksums apt prints, checked, unpacked, and the Debian patches applied in
# the order of debian/patches/series. Idempotent: an unpacked tree is reused. Prints
# LAMMPS_SOURCE_DIR=<tree>/src.
set -euo pipefail
DEST=${1:-build/deps/src}
MIRROR=${JKRFLOW_DEBIAN_MIRROR:-http://deb.debian.org/debian}
mkdir -p "$DEST"
DEST=$(cd "$DEST" && pwd)

for dir in "$DEST"/lammps-2025*/; do
  dir=${dir%/}
  [ -d "$dir" ] || continue
  if [ -f "$dir/.jkrflow-unpacked" ]; then echo "LAMMPS_SOURCE_DIR=$dir/src"; exit 0; fi
  rm -rf "$dir"   # left by an interrupted download or unpack
done

state="$DEST/apt-trixie"
mkdir -p "$state/lists/partial" "$state/cache/archives/partial"
echo "deb-src [signed-by=/usr/share/keyrings/debian-archive-keyring.gpg] $MIRROR trixie main" > "$state/sources.list"
apt_opts=(-o "Dir::State::Lists=$state/lists" -o "Dir::Etc::SourceList=$state/sources.list"
          -o "Dir::Etc::SourceParts=/dev/null" -o "Dir::Cache=$state/cache")
apt-get "${apt_opts[@]}" update -qq >/dev/null 2>&1 || {
  echo "fetch-lammps-trixie: 'apt-get update' of the trixie source index failed (no network to $MIRROR?)" >&2; exit 1; }
uris=$(apt-get "${apt_opts[@]}" source --print-uris lammps 2>/dev/null | grep -E "lammps_2025[^ ]*\.(orig|debian)\.tar\.xz") || {
  echo "fetch-lammps-trixie: trixie's source index lists no lammps 2025 tarballs" >&2; exit 1; }

dl="$DEST/lammps-trixie-dl"
rm -rf "$dl" && mkdir -p "$dl"
while read -r uri file _size sum; do
  uri=${uri//\'/}
  curl -sfSL -o "$dl/$file" "$uri" || { echo "fetch-lammps-trixie: download of $uri failed" >&2; exit 1; }
  echo "${sum#SHA256:}  $dl/$file" | sha256sum -c --quiet - || {
    echo "fetch-lammps-trixie: $file does not match the index's SHA256" >&2; exit 1; }
done <<< "$uris"

orig=$(ls "$dl"/*.orig.tar.xz)
version=$(basename "$orig" .orig.tar.xz | sed 's/^lammps_//')      # e.g. 20250204+dfsg.1
dir="$DEST/lammps-$version"
mkdir -p "$dl/orig" && tar -xJf "$orig" -C "$dl/orig"
mv "$dl/orig"/* "$dir"
tar -xJf "$dl"/*.debian.tar.xz -C "$dir"
if [ -f "$dir/debian/patches/series" ]; then
  while read -r p _; do
    case $p in ''|'#'*) continue ;; esac
    patch -d "$dir" -p1 -s --no-backup-if-mismatch < "$dir/debian/patches/$p" || {
      echo "fetch-lammps-trixie: Debian patch $p does not apply" >&2; exit 1; }
  done < "$dir/debian/patches/series"
fi
touch "$dir/.jkrflow-unpacked"
rm -rf "$dl"
echo "LAMMPS_SOURCE_DIR=$dir/src"
