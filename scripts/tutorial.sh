#!/usr/bin/env bash
# Regenerates every picture and command output of TUTORIAL.md with the project's own
# commands: one picture per tutorial step (assets/scenes/tutorial/) and the pictures of
# its claims (Blinn-Phong at 4x the exponent, the rule N . L > 0 dropped), the labelled
# grid of the six combinations, the flicker turntables and their figures, the
# large-triangle comparison of the tutorial and corrected sets, the figures of each
# step's claim (`tutorial claims`), the cost of each shading model (`bench --suite six`
# on step 09's scene) and the driver's output on the tutorial's printed shaders. The
# outputs are spliced into TUTORIAL.md between its `<!-- BEGIN name -->` /
# `<!-- END name -->` markers.
#
#   scripts/tutorial.sh [--out DIR] [--pictures-only]
#
# --pictures-only: the PNGs and GIFs of docs/tutorial/ alone, no figures and no
# TUTORIAL.md (what .ci/tutorial-pictures compares with the committed ones).
#
# DIR is laid out as the repository (DIR/docs/tutorial/, DIR/TUTORIAL.md: the repository's
# TUTORIAL.md, spliced), relative to the caller's directory; without --out, a new temporary
# folder, printed. `--out .` at the repository's root updates the committed files; the same
# binary writes the same bytes (tests/installed.rs).
# BLINN_PHONG: the binary to use (default: the release build, built first).
set -euo pipefail
caller=$PWD
cd "$(dirname "$0")/.."
root=""
pictures_only=false
while [ $# -gt 0 ]; do
    case "$1" in
        --out) root=${2:?--out needs a folder}; shift ;;
        --out=*) root=${1#--out=} ;;
        --pictures-only) pictures_only=true ;;
        *) echo "usage: scripts/tutorial.sh [--out DIR] [--pictures-only]" >&2; exit 1 ;;
    esac
    shift
done
. scripts/output.sh
root=$(out_root tutorial "$root")
bin=$(release_binary)
out=$root/docs/tutorial
mkdir -p "$out"
$pictures_only || [ "$(realpath "$root")" = "$(realpath .)" ] || cp TUTORIAL.md "$root/TUTORIAL.md"

steps=assets/scenes/tutorial
for scene in "$steps"/[0-9]*.toml; do
    "$bin" render "$scene" -o "$out/$(basename "$scene" .toml).png"
done
# The claims' other pictures: Blinn-Phong at 3 and 4 times step 03's exponent, and the
# rule N . L > 0 dropped.
for s in 192 256; do
    "$bin" render "$steps/04-blinn-phong.toml" --shininess $s -o "$out/04-blinn-phong-$s.png"
done
"$bin" render "$steps/04-specular-guard.toml" --no-specular-guard \
    -o "$out/04-specular-guard-off.png"
"$bin" grid "$steps/05-combination.toml" --size 240x180 -o "$out/grid.png"

for mesh in coarse fine; do
    for shading in gouraud phong; do
        "$bin" render "assets/scenes/tutorial/flicker-$mesh.toml" --shading "$shading" \
            --frames 36 -o "$out/flicker-$mesh-$shading.gif" 2>/dev/null
    done
done
$pictures_only || "$bin" tutorial flicker >"$out/flicker.md"

for set in tutorial corrected; do
    "$bin" render assets/scenes/large-triangle.toml --shaders "$set" --size 320x240 \
        -o "$out/large-triangle-$set.png"
done
figures=$out/large-triangle-compare.txt
$pictures_only && figures=/dev/null
"$bin" compare "$out/large-triangle-tutorial.png" "$out/large-triangle-corrected.png" \
    --diff "$out/large-triangle-diff.png" >"$figures"
if $pictures_only; then
    echo "wrote $out/"
    exit 0
fi

"$bin" tutorial verbatim >"$out/verbatim.txt"
"$bin" tutorial claims >"$out/claims.md"
# The cost of each shading model on step 09's scene (timings: they vary from run to run,
# so .ci/tutorial-pictures does not compare them).
"$bin" bench --suite six "$steps/09-phong-shading.toml" --size 1024x768 >"$out/shading-cost.md"

python3 - "$out" "$root/TUTORIAL.md" <<'PY'
import pathlib, re, sys
out = pathlib.Path(sys.argv[1])
doc = pathlib.Path(sys.argv[2])
text = doc.read_text()
bodies = {}
for name, fence in [("verbatim", "text"), ("flicker", None), ("large-triangle-compare", "text"),
                    ("shading-cost", None)]:
    ext = "md" if fence is None else "txt"
    body = (out / f"{name}.{ext}").read_text().rstrip("\n")
    bodies[name] = f"```{fence}\n{body}\n```" if fence else body
# bench's first line says what was measured; a blank line sets its table apart.
bodies["shading-cost"] = bodies["shading-cost"].replace("\n", "\n\n", 1)
# `tutorial claims` gives one section per claim, each after a `<!-- claim NAME -->` line.
for part in re.split(r"^<!-- claim ", (out / "claims.md").read_text(), flags=re.M)[1:]:
    name, body = part.split(" -->\n", 1)
    bodies[f"claim-{name}"] = body.rstrip("\n")
for name, body in bodies.items():
    pattern = re.compile(rf"(<!-- BEGIN {name} -->\n)(?:.*?\n)?(<!-- END {name} -->)", re.S)
    if not pattern.search(text):
        sys.exit(f"TUTORIAL.md has no {name} markers")
    text = pattern.sub(lambda m: m.group(1) + body + "\n" + m.group(2), text)
doc.write_text(text)
PY
echo "wrote $out/ and $root/TUTORIAL.md"
