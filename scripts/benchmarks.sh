#!/usr/bin/env bash
# Regenerates BENCHMARKS.md and its tables and charts under benchmarks/, and the measured
# frontier assets/frontier.toml that `render --max-rmse` builds in: the issue's targets,
# end-to-end wall time of `render` of the default scene (process start to PNG written),
# the six combinations on the bunny, the time-against-error sweep, every skip before and
# after, scaling, and turntable throughput. Each stage says how long it took, and
# BENCHMARKS.md the whole run's time. Measured on 2026-12-18 on this project's machine (an
# Intel Xeon, 2 threads, 24 GiB, llvmpipe), shared with other builds (load average 1.7 at
# the start, up to 5.9): 15 min 17 s, of which targets 89 s, sweep 109 s, quality 426 s,
# skips 50 s, scaling 14 s, turntable 11 s, and 218 s the end-to-end renders, the six
# combinations and the cold start (`time scripts/benchmarks.sh`, the release build built).
#
#   scripts/benchmarks.sh [--out DIR] [RUNS]
#
# DIR is laid out as the repository (DIR/BENCHMARKS.md, DIR/benchmarks/,
# DIR/assets/frontier.toml), relative to the caller's directory; without --out, a new
# temporary folder, printed. `--out .` at the repository's root updates the committed
# reports. RUNS: end-to-end runs of `render` (default 15).
# BLINN_PHONG: the binary to use (default: the release build, built first).
set -euo pipefail
caller=$PWD
cd "$(dirname "$0")/.."
root=""
runs=15
while [ $# -gt 0 ]; do
    case "$1" in
        --out) root=${2:?--out needs a folder}; shift 2 ;;
        --out=*) root=${1#--out=}; shift ;;
        [0-9]*) runs=$1; shift ;;
        *) echo "usage: scripts/benchmarks.sh [--out DIR] [RUNS]" >&2; exit 1 ;;
    esac
done
. scripts/output.sh
root=$(out_root benchmarks "$root")
out=$root/benchmarks
mkdir -p "$out" "$root/assets"
bin=$(release_binary)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
started=$(date +%s)
# stage NAME COMMAND...: runs the command (its stdout discarded), then says how long it took.
stage() {
    local name=$1 t0
    shift
    echo "benchmarks: $name" >&2
    t0=$(date +%s)
    "$@" >/dev/null
    echo "benchmarks: $name took $(( $(date +%s) - t0 )) s" >&2
}
load_start=$(cut -d' ' -f1-3 /proc/loadavg)

"$bin" render -o "$tmp/warm.png" # warm the page cache and the shader disk cache
times=()
for _ in $(seq "$runs"); do
    start=$(date +%s%N)
    "$bin" render -o "$tmp/out.png"
    end=$(date +%s%N)
    times+=($(( (end - start) / 1000 )))
done
median_us=$(printf '%s\n' "${times[@]}" | sort -n | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}')
min_us=$(printf '%s\n' "${times[@]}" | sort -n | head -1)
max_us=$(printf '%s\n' "${times[@]}" | sort -n | tail -1)

renderer=$("$bin" info | sed -n 's/^  GL_RENDERER: //p')
version=$("$bin" info | sed -n 's/^  GL_VERSION: //p')
cpu=$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ //')
frames=$("$bin" bench --suite six --size 1024x768 --frames 60 --warmup 10)
stage targets "$bin" bench --suite targets --out "$out"
stage sweep "$bin" bench --suite sweep --out "$out" --frontier "$root/assets/frontier.toml"
stage "quality picker on unseen scenes" "$bin" bench --suite quality --out "$out"
stage skips "$bin" bench --suite skips --out "$out"
stage scaling "$bin" bench --suite scaling --out "$out"
stage turntable "$bin" bench --suite turntable --out "$out"
echo "benchmarks: cold start" >&2
cold=$(scripts/cold-start.sh "$runs")
load_end=$(cut -d' ' -f1-3 /proc/loadavg)
took=$(( $(date +%s) - started ))
took="$(( took / 60 )) min $(( took % 60 )) s"

ms() { awk -v us="$1" 'BEGIN { printf "%.1f", us / 1000 }'; }
verdict=$(awk -v us="$median_us" 'BEGIN { print (us < 300000 ? "met" : "missed") }')
cat > "$root/BENCHMARKS.md" <<MD
# Benchmarks

Produced by \`scripts/benchmarks.sh --out .\` on $(date -u +%Y-%m-%d), in ${took} (the
release build already built). Timings are wall clock; compare numbers only within one run
of the script. Tables and charts: \`benchmarks/\`.

- Machine: ${cpu}, $(nproc) threads visible, $(awk '/MemTotal/ {printf "%.0f GiB", $2/1048576}' /proc/meminfo)
- Driver: ${renderer}, ${version} (LP_NUM_THREADS=${LP_NUM_THREADS:-default}: llvmpipe rasterizes on $(nproc) threads)
- Load average (1, 5, 15 min) at the start: ${load_start}; at the end: ${load_end}. The
  machine is shared: a load above the thread count means other work ran during the
  measurements, which inflates every time (ratios measured in one run suffer least).

## Targets

Each measured in this run (\`blinn-phong bench --suite targets\`, and the end-to-end time
below).

$(cat "$out/targets.md")
| \`render\` of the default scene, process start to PNG: report it, aim under 300 ms | median $(ms "$median_us") ms over ${runs} runs | ${verdict} |

$(cat "$out/targets-note.md")

## End to end: \`blinn-phong render -o out.png\` (default scene, 1024x768)

Process start to PNG written (context creation, shader compilation, bunny load, one
frame, readback, PNG encoding, atomic rename), over ${runs} runs:

| median ms | min ms | max ms |
|---:|---:|---:|
| $(ms "$median_us") | $(ms "$min_us") | $(ms "$max_us") |

## Frame time of the six combinations (bunny, 1024x768)

\`blinn-phong bench --suite six --size 1024x768 --frames 60 --warmup 10\`: each frame is
clear + draw + glFinish, timed by wall clock (llvmpipe's GL_TIME_ELAPSED query is not
usable; \`bench\` uses timer queries only on drivers where they are valid), no readback.

${frames#*$'\n'}

$(cat "$out/sweep-summary.md")

$(cat "$out/quality.md")

$(cat "$out/skips.md")

$(cat "$out/scaling.md")

$(cat "$out/turntable.md")

## Cold start: \`render\` against a bare EGL context

\`scripts/cold-start.sh\`: the whole process, \`blinn-phong render -o out.png\` of the default
scene against \`examples/bare_context.rs\` (creates a surfaceless OpenGL 3.3 context, asks
for GL_RENDERER, exits), alternating; then the phases inside one render.

| target | measured | |
|---|---|---|
${cold}

## Peers

\`scripts/peers.sh\` (installs f3d, Xvfb and pyrender where missing; minutes) is run apart
from this script; its last output is kept in \`benchmarks/peers.md\`:

$(cat benchmarks/peers.md 2>/dev/null || echo "(not measured yet: run scripts/peers.sh > benchmarks/peers.md)")

## How the throughput targets were worked

[benchmarks/investigations.md](benchmarks/investigations.md) (kept by hand): each change
before and after, the fixed-function floor, the GIF profile, the cold start's phases and
causes.
MD
echo "wrote $root/BENCHMARKS.md, $out/ and $root/assets/frontier.toml in ${took}"
