#!/usr/bin/env bash
# Cold start: `blinn-phong render` of the default scene (process start to PNG written)
# against `examples/bare_context.rs` (a process that only creates a surfaceless OpenGL 3.3
# context and exits), alternating run by run, medians; then one `render --timings`, the
# phases inside the process. Target: render <= 1.5x the bare context (wall time); the CPU
# times are printed beside it, as a loaded machine inflates the wall times.
# Usage: scripts/cold-start.sh [RUNS]    Prints a Markdown table and the phases.
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-15}
cargo build --release --quiet
cargo build --release --quiet --example bare_context
bin=target/release/blinn-phong
bare=target/release/examples/bare_context
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# shellcheck source=scripts/timing.sh
source scripts/timing.sh

"$bare" >/dev/null; "$bin" render -o "$tmp/warm.png" # page cache, shader disk cache
a=(); b=(); ca=(); cb=()
for _ in $(seq "$runs"); do
    read -r w c < <(wall_cpu "$bin" render -o "$tmp/out.png")
    a+=("$w"); ca+=("$c")
    read -r w c < <(wall_cpu "$bare")
    b+=("$w"); cb+=("$c")
done
render_us=$(printf '%s\n' "${a[@]}" | median)
bare_us=$(printf '%s\n' "${b[@]}" | median)
render_cpu=$(printf '%s\n' "${ca[@]}" | median)
bare_cpu=$(printf '%s\n' "${cb[@]}" | median)
ratio=$(awk -v a="$render_us" -v b="$bare_us" 'BEGIN { printf "%.2f", a / b }')
cpu_ratio=$(awk -v a="$render_cpu" -v b="$bare_cpu" 'BEGIN { printf "%.2f", a / b }')
verdict=$(awk -v r="$ratio" 'BEGIN { print (r <= 1.5 ? "met" : "missed") }')
ms() { awk -v us="$1" 'BEGIN { printf "%.1f", us / 1000 }'; }
echo "| \`render\` of the default scene against a bare EGL context program: <= 1.5x | $(ms "$render_us") ms against $(ms "$bare_us") ms (medians of $runs alternating runs, process start to exit): ${ratio}x; CPU time (user + system) $(ms "$render_cpu") ms against $(ms "$bare_cpu") ms: ${cpu_ratio}x | ${verdict} |"
echo
echo "$(nproc) CPU threads, load average $(cut -d' ' -f1-3 /proc/loadavg) after the runs."
echo
echo "Phases of one \`render --timings\` (default scene, 1024x768):"
echo
echo '```'
"$bin" render --timings -o "$tmp/timed.png" 2>&1
echo '```'
