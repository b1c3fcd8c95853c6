#!/usr/bin/env bash
# The mesh scale table of issue 20: `blinn-phong bench --suite meshes` (UV spheres of 10k
# to 10M triangles as PLY, STL and OBJ, and a SketchUp-like textured OBJ of 5,391 groups,
# each rendered by `render --mesh FILE --size 1024x768 --timings` as a child process),
# with tobj's OBJ load and f3d end to end on the same files side by side. f3d runs under
# an Xvfb started here. Installs what is missing (apt-get: f3d xvfb xauth) on first use.
# The models take GBs: they go into OUT (default: a folder in $TMPDIR, never the repo).
# Usage: scripts/meshes.sh [--out DIR] [bench options: --quick, --runs N, --up-to N ...]
# e.g.   scripts/meshes.sh --out /tmp/meshes --up-to 2000000
set -euo pipefail
cd "$(dirname "$0")/.."
out=""
args=()
while [ $# -gt 0 ]; do
    case "$1" in
        --out) out=$2; shift 2 ;;
        --out=*) out=${1#--out=}; shift ;;
        *) args+=("$1"); shift ;;
    esac
done
[ -n "$out" ] || out=$(mktemp -d "${TMPDIR:-/tmp}/blinn-phong-meshes.XXXXXX")

if ! command -v f3d >/dev/null || ! command -v Xvfb >/dev/null || ! command -v xauth >/dev/null; then
    echo "meshes: installing f3d, xvfb and xauth" >&2
    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq f3d xvfb xauth >&2 \
        || echo "meshes: the install failed: the table will have no f3d column" >&2
fi
cargo build --release --quiet
bin=target/release/blinn-phong

xvfb=""
if command -v Xvfb >/dev/null; then
    display=:$((90 + RANDOM % 100))
    Xvfb "$display" -screen 0 1280x1024x24 -nolisten tcp >/dev/null 2>&1 &
    xvfb=$!
    trap 'kill "$xvfb" 2>/dev/null || true' EXIT
    sleep 2
    if kill -0 "$xvfb" 2>/dev/null; then
        export DISPLAY=$display
    else
        echo "meshes: Xvfb did not start: the table will have no f3d column" >&2
        unset DISPLAY
    fi
fi

mkdir -p "$out"
"$bin" bench --suite meshes --out "$out" ${args[@]+"${args[@]}"} | tee "$out/stdout.md"
echo
echo "meshes: table in $out/meshes.md (and $out/meshes.csv), plot in $out/meshes.png"
