#!/usr/bin/env bash
# A newcomer's first hour, measured: clones the repository (at REV, HEAD by default) into a
# new temporary folder, empties the cargo cache for it (a CARGO_HOME of its own, so every
# crate is downloaded and compiled, as on a fresh machine), then runs the README's two
# commands one after the other and prints, for each, its wall time and the disk that the
# build folder and the cargo cache take after it, as a Markdown table.
#
#   scripts/first-hour.sh [REV] [--out DIR]
#
# --out DIR writes the table to DIR/first-hour.md as well (nothing is written into the
# repository otherwise). Needs crates.io reachable, and the system packages the tests need
# (the test command installs them where it may; their install time is not counted when they
# are there already). Takes about as long as the two commands: about 6 minutes on 2 cores.
# Run it on a quiet machine: other builds slow it down.
set -euo pipefail
caller=$PWD
cd "$(dirname "$0")/.."
repo=$PWD
rev=HEAD
out=
while [ $# -gt 0 ]; do
    case $1 in
    --out)
        out=${2:?--out needs a directory}
        case $out in /*) ;; *) out=$caller/$out ;; esac
        shift 2
        ;;
    -h | --help)
        sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//'
        exit 0
        ;;
    -*)
        echo "first-hour.sh: unknown option '$1' (see --help)" >&2
        exit 2
        ;;
    *)
        rev=$1
        shift
        ;;
    esac
done
tmp=$(mktemp -d "${TMPDIR:-/tmp}/first-hour.XXXXXX")
echo "first-hour: cloning $rev into $tmp/clone, cargo cache $tmp/cargo-home" >&2
git clone --quiet "$repo" "$tmp/clone"
git -C "$tmp/clone" checkout --quiet "$(git rev-parse "$rev")"
# The toolchain stays where rustup keeps it; only the crates' cache starts empty.
export CARGO_HOME=$tmp/cargo-home
mkdir -p "$CARGO_HOME"
cd "$tmp/clone"
mib() { du -sm "$1" 2>/dev/null | cut -f1; }
rows=()
run() {
    local label=$1
    shift
    local start end status=0
    start=$(date +%s)
    "$@" >"$tmp/$label.log" 2>&1 || status=$?
    end=$(date +%s)
    local t=$((end - start))
    rows+=("| \`$*\` | $((t / 60)) min $((t % 60)) s | $status | $(mib target) MiB | $(mib "$CARGO_HOME") MiB |")
    echo "first-hour: $label: ${t} s, exit $status (log: $tmp/$label.log)" >&2
}
run render cargo run --release -- render -o bunny.png
run tests scripts/test.sh
{
    echo "Commit $(git rev-parse --short HEAD), $(nproc) cores, $(rustc --version | cut -d' ' -f1-2), $(date -u +%Y-%m-%d)."
    echo
    echo "| command | wall time | exit | target/ after | cargo cache after |"
    echo "|---|---:|---:|---:|---:|"
    printf '%s\n' "${rows[@]}"
} | tee "$tmp/first-hour.md"
# The build and the crates go (a gigabyte or more); the logs and the table stay.
rm -rf "$tmp/clone/target" "$CARGO_HOME"
if [ -n "$out" ]; then
    mkdir -p "$out"
    cp "$tmp/first-hour.md" "$out/first-hour.md"
    echo "first-hour: wrote $out/first-hour.md" >&2
fi
