#!/usr/bin/env bash
# glTF sample models beside f3d (issue 23): each sample below, from the Debian package
# assimp-testmodels 5.2.5~ds0-1 (the corpus's, scripts/corpus/packages.tsv), rendered by
# `blinn-phong render SCENE --mesh FILE --size WxH` (SCENE: one object without a material, so
# the files' own materials show) and by f3d (Debian `f3d`, under an Xvfb started
# here; black background, its default lighting) at the same size, tiled in pairs with
# scripts/corpus/sheet.py: each row one model, ours on the left, f3d's on the right, labelled
# with the row's number (the list printed, and in README.md's glTF section).
# Installs what is missing (apt-get: f3d xvfb xauth) on first use; the package is fetched with
# `apt-get download` into $CORPUS_CACHE (target/corpus by default), as scripts/corpus.sh does.
#
#   scripts/gltf-sheet.sh                # into a new temporary folder (printed)
#   scripts/gltf-sheet.sh --out docs     # docs/gltf-f3d.png: the committed one
#   BLINN_PHONG=path/to/binary scripts/gltf-sheet.sh --out DIR
set -euo pipefail
caller=$PWD
cd "$(dirname "$0")/.."
# shellcheck source=scripts/output.sh
source scripts/output.sh
out=""
while [ $# -gt 0 ]; do
    case $1 in
    --out) out=${2:?--out needs a directory}; shift 2 ;;
    -h | --help) sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//'; exit 0 ;;
    *) echo "gltf-sheet.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
    esac
done
out=$(out_root gltf-sheet "$out")
mkdir -p "$out"
size=256x192
models=(
    BoxTextured-glTF-Binary/BoxTextured.glb
    BoxTextured-glTF-pbrSpecularGlossiness/BoxTextured.gltf
    2CylinderEngine-glTF-Binary/2CylinderEngine.glb
    textureTransform/TextureTransformTest.gltf
    ClearCoat-glTF/ClearCoatTest.gltf
    glTF-Sample-Models/AnimatedMorphCube-glTF/AnimatedMorphCube.gltf
    simple_skin/simple_skin.gltf
    BoxTexcoords-glTF/boxTexcoords.gltf
    # Through the file's first camera: ours with --camera file, f3d with --camera-index=0.
    cameras/Cameras.gltf@camera
)

cache=target/corpus
if [ -n "${CORPUS_CACHE:-}" ]; then
    cache=$CORPUS_CACHE
    [[ $cache == /* ]] || cache=$caller/$cache
fi
root=$cache/root/assimp-testmodels
if [ "$(cat "$root/.fetched" 2>/dev/null)" != "debian 5.2.5~ds0-1" ]; then
    dl=$cache/download/debian
    mkdir -p "$dl"
    deb=$(find "$dl" -maxdepth 1 -name 'assimp-testmodels_5.2.5~ds0-1_*.deb' | head -n 1)
    if [ -z "$deb" ]; then
        (cd "$dl" && apt-get download "assimp-testmodels=5.2.5~ds0-1") >&2
        deb=$(find "$dl" -maxdepth 1 -name 'assimp-testmodels_5.2.5~ds0-1_*.deb' | head -n 1)
    fi
    rm -rf "$root"
    mkdir -p "$root"
    dpkg-deb -x "$deb" "$root"
    echo "debian 5.2.5~ds0-1" >"$root/.fetched"
fi
models_dir=$root/usr/share/assimp/models/glTF2

if ! command -v f3d >/dev/null || ! command -v Xvfb >/dev/null || ! command -v xauth >/dev/null; then
    echo "gltf-sheet: installing f3d, xvfb and xauth" >&2
    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq f3d xvfb xauth >&2
fi
bin=$(release_binary)
display=:$((90 + RANDOM % 100))
Xvfb "$display" -screen 0 1280x1024x24 -nolisten tcp >/dev/null 2>&1 &
xvfb=$!
work=$(mktemp -d "${TMPDIR:-/tmp}/gltf-sheet.XXXXXX")
trap 'kill "$xvfb" 2>/dev/null || true; rm -rf "$work"' EXIT
sleep 2

# A scene whose object sets no material: the files' own materials show, and what a file
# leaves unset is the project's default (`render --mesh` alone would fill it with the
# bundled bunny's material). No [[light]]: the key light of any fitted mesh.
printf '[[object]]\nprimitive = "bunny"\n' >"$work/scene.toml"
tiles=()
n=0
for entry in "${models[@]}"; do
    n=$((n + 1))
    m=${entry%@camera}
    file=$models_dir/$m
    ours=() theirs=()
    if [ "$m" != "$entry" ]; then
        ours=(--camera file) theirs=(--camera-index=0)
    fi
    "$bin" render "$work/scene.toml" --mesh "$file" "${ours[@]}" --size "$size" -o "$work/$n-ours.png" 2>"$work/$n-ours.log" \
        || { echo "gltf-sheet: $m: $(tail -n 1 "$work/$n-ours.log")" >&2; exit 1; }
    DISPLAY=$display f3d --output="$work/$n-f3d.png" --resolution="${size/x/,}" \
        --bg-color=0,0,0 "${theirs[@]}" "$file" >"$work/$n-f3d.log" 2>&1 \
        || { echo "gltf-sheet: f3d on $m: $(tail -n 1 "$work/$n-f3d.log")" >&2; exit 1; }
    tiles+=("$n=$work/$n-ours.png" "$n=$work/$n-f3d.png")
    echo "$n	$entry	$(grep -c '^warning' "$work/$n-ours.log" || true) warnings"
done
python3 scripts/corpus/sheet.py "$out/gltf-f3d.png" 2 "${tiles[@]}"
echo "gltf-sheet: $out/gltf-f3d.png ($n rows: blinn-phong left, $(f3d --version 2>&1 | head -n 1) right)"
