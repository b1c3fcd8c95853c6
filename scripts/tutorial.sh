#!/usr/bin/env bash
# Regenerates every picture and command output of TUTORIAL.md with the project's own
# commands: one picture per tutorial step (assets/scenes/tutorial/), the flicker
# turntables and their figures, the large-triangle comparison of the tutorial and
# corrected sets, and the driver's output on the tutorial's printed shaders. The outputs
# are spliced into TUTORIAL.md between its `<!-- BEGIN name -->` / `<!-- END name -->`
# markers.
#
#   scripts/tutorial.sh [--out DIR]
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
case "${1:-}" in
    --out) root=${2:?--out needs a folder} ;;
    --out=*) root=${1#--out=} ;;
    "") ;;
    *) echo "usage: scripts/tutorial.sh [--out DIR]" >&2; exit 1 ;;
esac
. scripts/output.sh
root=$(out_root tutorial "$root")
bin=$(release_binary)
out=$root/docs/tutorial
mkdir -p "$out"
[ "$(realpath "$root")" = "$(realpath .)" ] || cp TUTORIAL.md "$root/TUTORIAL.md"

for scene in assets/scenes/tutorial/[0-9]*.toml; do
    "$bin" render "$scene" -o "$out/$(basename "$scene" .toml).png"
done

for mesh in coarse fine; do
    for shading in gouraud phong; do
        "$bin" render "assets/scenes/tutorial/flicker-$mesh.toml" --shading "$shading" \
            --frames 36 -o "$out/flicker-$mesh-$shading.gif" 2>/dev/null
    done
done
"$bin" tutorial flicker >"$out/flicker.md"

for set in tutorial corrected; do
    "$bin" render assets/scenes/large-triangle.toml --shaders "$set" --size 320x240 \
        -o "$out/large-triangle-$set.png"
done
"$bin" compare "$out/large-triangle-tutorial.png" "$out/large-triangle-corrected.png" \
    --diff "$out/large-triangle-diff.png" >"$out/large-triangle-compare.txt"

"$bin" tutorial verbatim >"$out/verbatim.txt"

python3 - "$out" "$root/TUTORIAL.md" <<'PY'
import pathlib, re, sys
out = pathlib.Path(sys.argv[1])
doc = pathlib.Path(sys.argv[2])
text = doc.read_text()
for name, fence in [("verbatim", "text"), ("flicker", None), ("large-triangle-compare", "text")]:
    ext = "md" if fence is None else "txt"
    body = (out / f"{name}.{ext}").read_text().rstrip("\n")
    if fence:
        body = f"```{fence}\n{body}\n```"
    pattern = re.compile(rf"(<!-- BEGIN {name} -->\n)(?:.*?\n)?(<!-- END {name} -->)", re.S)
    if not pattern.search(text):
        sys.exit(f"TUTORIAL.md has no {name} markers")
    text = pattern.sub(lambda m: m.group(1) + body + "\n" + m.group(2), text)
doc.write_text(text)
PY
echo "wrote $out/ and $root/TUTORIAL.md"
