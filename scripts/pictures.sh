#!/usr/bin/env bash
# Regenerates the pictures the README shows, with the project's own commands: the six
# combinations of shading and reflection model on the default scene, one PNG each (the
# README lays them out in a labelled table), and the same six tiled by `grid`.
#
#   scripts/pictures.sh [--out DIR]
#
# DIR is laid out as the repository (DIR/docs/*.png), relative to the caller's directory;
# without --out, a new temporary folder, printed. `--out .` at the repository's root updates
# the committed pictures; the same binary writes the same bytes (tests/installed.rs).
# BLINN_PHONG: the binary to use (default: the release build, built first).
set -euo pipefail
caller=$PWD
cd "$(dirname "$0")/.."
out=""
case "${1:-}" in
    --out) out=${2:?--out needs a folder} ;;
    --out=*) out=${1#--out=} ;;
    "") ;;
    *) echo "usage: scripts/pictures.sh [--out DIR]" >&2; exit 1 ;;
esac
. scripts/output.sh
out=$(out_root pictures "$out")
bin=$(release_binary)
mkdir -p "$out/docs"
for reflection in phong blinn-phong; do
    for shading in flat gouraud phong; do
        "$bin" render --size 320x240 --shading "$shading" --reflection "$reflection" \
            -o "$out/docs/$shading-$reflection.png"
    done
done
"$bin" grid --size 320x240 -o "$out/docs/six-combinations.png"

echo "wrote $out/docs/*.png"
