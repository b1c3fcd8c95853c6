"""Is the model in a rendered PNG lit? One line per image, from its pixels and those of the
same view lit by the ambient term alone.

The model's pixels are those that are not the background colour; a pixel's brightness is
the largest of its R, G and B (so that a saturated blue counts as bright).

The judgement: the light reaches a pixel where it is at least REACH times as bright as
the same pixel of the ambient picture (the same render with the ambient term alone,
`render --shaders tutorial --terms ambient`: the texture, vertex colours and material
times the light's ambient intensity, as the corrected set's ambient term) and at least
REACH_LSB brighter. The image is `lit` when the light reaches at least MIN_SHARE of the
model's pixels. The ratio does not depend on the model's own colours where its material
reflects the ambient and the diffuse light in one proportion (scripts/corpus.sh draws both
pictures with scripts/corpus/neutral.toml's material for that): a dark material that the
light reaches is lit, and a white one that only the ambient term reaches (inward normals, a
surface seen from its unlit side) is not, however many pixels either covers.

Where there is no ambient picture (the tutorial set refuses to draw cut-out textures and
point clouds without normals) the judgement falls back to brightness alone: at least
MIN_SHARE of the model's pixels brighter than LEVEL, well above the ambient floor of the
default white material (26). That share (`bright`) is printed for every image as a
cross-check.

    python3 scripts/corpus/lit.py [--background R,G,B] IMAGE[=AMBIENT]...
    IMAGE: pixels N reached R% bright B%: lit      (or: dark; reached - without AMBIENT)
"""

import argparse
import os
import sys

sys.dont_write_bytecode = True  # nothing written beside the script
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import png  # noqa: E402

LEVEL = 40
MIN_SHARE = 0.25
REACH = 2.0
REACH_LSB = 8


def measure(path, background, ambient=None):
    """(model pixels, share of them brighter than LEVEL, share the light reaches or None
    without an ambient picture) of one image."""
    width, height, rows = png.read(path)
    floor = None
    if ambient is not None:
        w, h, floor = png.read(ambient)
        if (w, h) != (width, height):
            raise png.PngError(f"{ambient} is {w}x{h}, {path} {width}x{height}")
    count = bright = reached = 0
    bg = bytes(background)
    for y, row in enumerate(rows):
        for x in range(width):
            rgb = row[3 * x : 3 * x + 3]
            if rgb == bg:
                continue
            count += 1
            level = max(rgb)
            if level > LEVEL:
                bright += 1
            if floor is not None:
                base = max(floor[y][3 * x : 3 * x + 3])
                if level >= REACH * base and level >= base + REACH_LSB:
                    reached += 1
    share = (lambda k: k / count if count else 0.0)
    return count, share(bright), (share(reached) if floor is not None else None)


def is_lit(count, bright, reached=None):
    """The verdict on one image's measure: by the share the light reaches where there is an
    ambient picture, else by brightness."""
    share = bright if reached is None else reached
    return count > 0 and share >= MIN_SHARE


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--background", default="0,0,0", help="R,G,B (0-255)")
    parser.add_argument("images", nargs="+", help="IMAGE or IMAGE=AMBIENT")
    args = parser.parse_args()
    background = tuple(int(v) for v in args.background.split(","))
    for spec in args.images:
        path, _, ambient = spec.partition("=")
        try:
            count, bright, reached = measure(path, background, ambient or None)
        except (OSError, png.PngError) as err:
            print(f"{path}: unreadable: {err}")
            continue
        verdict = "lit" if is_lit(count, bright, reached) else "dark"
        reach = "-" if reached is None else f"{100 * reached:.0f}%"
        print(f"{path}: pixels {count} reached {reach} bright {100 * bright:.0f}%: {verdict}")


if __name__ == "__main__":
    main()
