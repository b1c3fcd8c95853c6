#!/usr/bin/env bash
# Frame times of two builds side by side, for a change that must not be slower:
#
#   scripts/bench-before-after.sh OLD_BINARY NEW_BINARY [ROUNDS]
#
# `bench --suite six` (the bunny at 1024x768, 100 frames after 10 warm-up) ROUNDS times for
# each build (default 6), the order of the two builds alternating from round to round so
# that neither always runs on a warmer or busier machine; then `bench --suite skips` twice
# for each (old, new, new, old). Prints one Markdown table per suite: the median over the
# rounds, its range, and the ratio new/old. On llvmpipe the spread between rounds of one
# build is 10-20%, so read a ratio inside the ranges as "no measurable difference".
set -euo pipefail
old=$(realpath "$1")
new=$(realpath "$2")
rounds=${3:-6}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

for r in $(seq "$rounds"); do
    if ((r % 2)); then order="new old"; else order="old new"; fi
    for w in $order; do
        bin=$old
        [[ $w == new ]] && bin=$new
        "$bin" bench --suite six --size 1024x768 --frames 100 --warmup 10 2>/dev/null |
            grep '^| [a-z]' | grep -v '^| shading' | sed "s/^/$w /" >>"$work/six.txt"
    done
done
for w in old new new old; do
    bin=$old
    [[ $w == new ]] && bin=$new
    out=$work/skips-$w-$RANDOM
    "$bin" bench --suite skips --out "$out" >/dev/null 2>&1
    grep '^| ' "$out/skips.md" | grep -v '^| skip\|^|---\| ns |' | sed "s/^/$w /" >>"$work/skips.txt"
done

python3 - "$work" "$rounds" <<'EOF'
import collections, statistics, sys

work, rounds = sys.argv[1], sys.argv[2]


def rows(path):
    d = collections.OrderedDict()
    for line in open(path):
        who, rest = line.split(" ", 1)
        cells = [c.strip() for c in rest.strip().strip("|").split("|")]
        d.setdefault(tuple(cells[:2]), {"old": [], "new": []})[who].append(cells)
    return d


def cell(values):
    return f"{statistics.median(values):.2f} ({min(values):.2f}-{max(values):.2f})"


print(f"bench --suite six, median frame ms over {rounds} rounds each (range):\n")
print("| shading | reflection | before ms | after ms | after/before |")
print("|---|---|---:|---:|---:|")
for (shading, reflection), v in rows(f"{work}/six.txt").items():
    o = [float(c[3]) for c in v["old"]]
    n = [float(c[3]) for c in v["new"]]
    ratio = statistics.median(n) / statistics.median(o)
    print(f"| {shading} | {reflection} | {cell(o)} | {cell(n)} | {ratio:.2f} |")

print("\nbench --suite skips, two runs each; frame ms with the skip and without it:\n")
print("| skip | scene | with, before | with, after | after/before | without, before | without, after | after/before |")
print("|---|---|---:|---:|---:|---:|---:|---:|")
for (skip, scene), v in rows(f"{work}/skips.txt").items():
    ow = [float(c[3]) for c in v["old"]]
    nw = [float(c[3]) for c in v["new"]]
    oo = [float(c[2]) for c in v["old"]]
    no = [float(c[2]) for c in v["new"]]
    rw = statistics.median(nw) / statistics.median(ow)
    ro = statistics.median(no) / statistics.median(oo)
    print(f"| {skip} | {scene} | {cell(ow)} | {cell(nw)} | {rw:.2f} | {cell(oo)} | {cell(no)} | {ro:.2f} |")
EOF
