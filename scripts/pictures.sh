#!/usr/bin/env bash
# Regenerates the pictures the README shows, with the project's own commands: the six
# combinations of shading and reflection model on the default scene, one PNG each (the
# README lays them out in a labelled table), and the same six tiled by `grid`.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet
bin=target/release/blinn-phong
for reflection in phong blinn-phong; do
    for shading in flat gouraud phong; do
        "$bin" render --size 320x240 --shading "$shading" --reflection "$reflection" \
            -o "docs/$shading-$reflection.png"
    done
done
"$bin" grid --size 320x240 -o docs/six-combinations.png

echo "wrote docs/*.png docs/*.gif"
