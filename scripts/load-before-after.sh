#!/usr/bin/env bash
# The mesh load time of two builds side by side, for a change to loading that must not be
# slower:
#
#   scripts/load-before-after.sh OLD_BINARY NEW_BINARY MODELS_DIR [ROUNDS] [SIZE]
#
# MODELS_DIR holds `sphere-SIZE.{ply,stl,obj}` (SIZE default 2m), as `scripts/meshes.sh
# --out DIR --up-to 2000000` leaves them in DIR/models. Each round renders each file
# (`render --mesh FILE --timings`, 320x240) with OLD, NEW with `--normals file`, and NEW
# as it is, in turn; the time is the "meshes (read, parse, normals)" phase. Prints the
# median and the best of the ROUNDS (default 7) per file and build, in ms.
set -euo pipefail
old=$(realpath "$1")
new=$(realpath "$2")
models=$3
rounds=${4:-7}
size=${5:-2m}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

load_ms() { # binary file [args...]
    local bin=$1 file=$2
    shift 2
    "$bin" render --mesh "$file" "$@" --size 320x240 --timings -o "$work/out.png" 2>&1 |
        awk '/meshes \(read, parse, normals\)/ {print $1}'
}

echo "| file | build | median ms | best ms |"
echo "|---|---|---:|---:|"
for f in ply stl obj; do
    file=$models/sphere-$size.$f
    : >"$work/old" && : >"$work/file" && : >"$work/new"
    for _ in $(seq "$rounds"); do
        load_ms "$old" "$file" >>"$work/old"
        load_ms "$new" "$file" --normals file >>"$work/file"
        load_ms "$new" "$file" >>"$work/new"
    done
    for w in old file new; do
        label=$w
        [[ $w == file ]] && label="new, --normals file"
        sort -n "$work/$w" | awk -v f="sphere-$size.$f" -v b="$label" \
            '{v[NR] = $1} END {printf "| %s | %s | %.1f | %.1f |\n", f, b, v[int((NR + 1) / 2)], v[1]}'
    done
done
