"""Is the model in a rendered PNG lit? One line per image, from its pixels alone.

The model's pixels are those that are not the background colour; a pixel's brightness is
the largest of its R, G and B (so that a saturated blue counts as bright). The image is
`lit` when at least MIN_SHARE of the model's pixels are brighter than LEVEL. A surface the
light does not reach still gets the ambient term, 0.1 of the material's ambient colour: 26
for the default white material, which is what a mesh with inward normals or reversed
winding shows everywhere. LEVEL sits well above that floor; MIN_SHARE asks that a fair part
of the model be lit, not only an edge.

    python3 scripts/corpus/lit.py [--background R,G,B] IMAGE...
    IMAGE: pixels N bright B%: lit      (or: dark)
"""

import argparse
import os
import sys

sys.dont_write_bytecode = True  # nothing written beside the script
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import png  # noqa: E402

LEVEL = 40
MIN_SHARE = 0.25


def measure(path, background):
    """(model pixels, share of them brighter than LEVEL) of one image."""
    width, height, rows = png.read(path)
    count = 0
    bright = 0
    bg = bytes(background)
    for row in rows:
        for x in range(width):
            rgb = row[3 * x : 3 * x + 3]
            if rgb == bg:
                continue
            count += 1
            if max(rgb) > LEVEL:
                bright += 1
    return count, (bright / count if count else 0.0)


def is_lit(count, share):
    """The verdict on one image's measure."""
    return count > 0 and share >= MIN_SHARE


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--background", default="0,0,0", help="R,G,B (0-255)")
    parser.add_argument("images", nargs="+")
    args = parser.parse_args()
    background = tuple(int(v) for v in args.background.split(","))
    for path in args.images:
        try:
            count, share = measure(path, background)
        except (OSError, png.PngError) as err:
            print(f"{path}: unreadable: {err}")
            continue
        verdict = "lit" if is_lit(count, share) else "dark"
        print(f"{path}: pixels {count} bright {100 * share:.0f}%: {verdict}")


if __name__ == "__main__":
    main()
