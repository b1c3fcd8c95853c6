#!/usr/bin/env bash
# This project against two tools a user might pick instead, on the same OBJ (the bundled
# bunny) and size, in one run (ratios are the numbers to read; absolute times depend on
# the machine and its load):
#   - f3d (Debian package `f3d`) end to end: process start to PNG (`--output`). On Debian
#     12 it needs an X server: it runs under one Xvfb started once, before the timings.
#   - pyrender (PyPI, PYOPENGL_PLATFORM=egl, in a venv under target/) end to end (python
#     start to PNG) and per frame (render() with its readback, median).
#   - blinn-phong: `render --mesh OBJ --size WxH -o out.png` end to end, and the median
#     frame time of `bench --suite six` (Phong shading, Blinn-Phong reflection) per frame.
# End-to-end times are medians of RUNS runs, the tools alternating run by run.
# Installs what is missing (apt-get: f3d xvfb xauth; pip: pyrender) on first use.
# Usage: scripts/peers.sh [RUNS] [WxH]    Prints a Markdown table.
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-7}
size=${2:-1024x768}
w=${size%x*}
h=${size#*x}
obj=assets/models/bunny.obj
venv=target/peers-venv

if ! command -v f3d >/dev/null || ! command -v Xvfb >/dev/null; then
    echo "peers: installing f3d and xvfb" >&2
    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq f3d xvfb xauth >&2
fi
if [ ! -x "$venv/bin/python" ] || ! "$venv/bin/python" -c 'import pyrender' 2>/dev/null; then
    echo "peers: installing pyrender into $venv" >&2
    python3 -m venv "$venv"
    "$venv/bin/pip" install -q pyrender >&2
fi
cargo build --release --quiet
bin=target/release/blinn-phong
tmp=$(mktemp -d)
display=:$((90 + RANDOM % 100))
Xvfb "$display" -screen 0 1280x1024x24 -nolisten tcp >/dev/null 2>&1 &
xvfb=$!
trap 'kill "$xvfb" 2>/dev/null; rm -rf "$tmp"' EXIT
sleep 2

# shellcheck source=scripts/timing.sh
source scripts/timing.sh

ours() { "$bin" render --mesh "$obj" --size "$size" -o "$tmp/ours.png"; }
f3d_run() { DISPLAY=$display f3d --output="$tmp/f3d.png" --resolution="$w,$h" "$obj"; }
pyrender_run() { PYOPENGL_PLATFORM=egl "$venv/bin/python" scripts/peers_pyrender.py "$obj" "$w" "$h" 0 "$tmp/py.png"; }

# One untimed run of each (page cache, shader caches), and a check that each wrote a PNG.
ours; f3d_run >/dev/null 2>&1; pyrender_run
for f in ours f3d py; do
    [ -s "$tmp/$f.png" ] || { echo "peers: $f wrote no PNG" >&2; exit 1; }
done
a=(); b=(); c=()
for _ in $(seq "$runs"); do
    a+=("$(wall ours)")
    b+=("$(wall f3d_run)")
    c+=("$(wall pyrender_run)")
done
ours_us=$(printf '%s\n' "${a[@]}" | median)
f3d_us=$(printf '%s\n' "${b[@]}" | median)
py_us=$(printf '%s\n' "${c[@]}" | median)
py_frame=$(PYOPENGL_PLATFORM=egl "$venv/bin/python" scripts/peers_pyrender.py "$obj" "$w" "$h" 30 "$tmp/py.png" | sed -n 's/^per_frame_ms //p')
ours_frame=$("$bin" bench --suite six --mesh "$obj" --size "$size" --frames 30 --warmup 5 | awk -F'|' '$2 ~ /phong/ && $3 ~ /blinn-phong/ {gsub(/ /, "", $5); print $5}')

ms() { awk -v us="$1" 'BEGIN { printf "%.1f", us / 1000 }'; }
ratio() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.1f", b / a }'; }
renderer=$("$bin" info | sed -n 's/^  GL_RENDERER: //p')
echo "Bunny ($obj), ${size}, ${renderer}; $(f3d --version 2>&1 | head -1), pyrender $("$venv/bin/python" -c 'import pyrender; print(pyrender.__version__)'); $(nproc) threads, load $(cut -d' ' -f1-3 /proc/loadavg)."
echo
echo "| measurement | blinn-phong | peer | peer / blinn-phong |"
echo "|---|---:|---:|---:|"
echo "| end to end vs f3d (under Xvfb), median of $runs | $(ms "$ours_us") ms | $(ms "$f3d_us") ms | $(ratio "$ours_us" "$f3d_us")x |"
echo "| end to end vs pyrender (EGL), median of $runs | $(ms "$ours_us") ms | $(ms "$py_us") ms | $(ratio "$ours_us" "$py_us")x |"
echo "| per frame vs pyrender (ours: draw + glFinish, no readback, about 2 ms more with it; pyrender: render() with its readback), median of 30 | ${ours_frame} ms | ${py_frame} ms | $(awk -v a="$ours_frame" -v b="$py_frame" 'BEGIN { printf "%.1f", b / a }')x |"
