"""Tile PNGs of one size into a contact sheet, each tile labelled in its top-left corner.

    python3 scripts/corpus/sheet.py OUT.png COLUMNS LABEL=IMAGE...

A label is digits, '+', '-', 'x', 'y', 'z' (drawn as capitals) and spaces (a tile's number, an up axis). Tiles
are separated by a 2-pixel grey gap, so that black backgrounds stay apart.
"""

import os
import sys

sys.dont_write_bytecode = True  # nothing written beside the script
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import png  # noqa: E402

# 3x5 glyphs, one string of 15 cells per character, row by row.
GLYPHS = {
    "0": "111101101101111",
    "1": "010110010010111",
    "2": "111001111100111",
    "3": "111001111001111",
    "4": "101101111001001",
    "5": "111100111001111",
    "6": "111100111101111",
    "7": "111001001001001",
    "8": "111101111101111",
    "9": "111101111001111",
    "+": "000010111010000",
    "-": "000000111000000",
    "x": "101101010101101",
    "y": "101101010010010",
    "z": "111001010100111",
    " ": "000000000000000",
}
SCALE = 2
GAP = 2
GAP_RGB = (64, 64, 64)


def label(tile, width, text):
    """Draw text in white on a black box at the tile's top-left corner."""
    box_w = (4 * len(text) + 1) * SCALE
    box_h = 7 * SCALE
    for y in range(min(box_h, len(tile))):
        for x in range(min(box_w, width)):
            tile[y][3 * x : 3 * x + 3] = b"\x00\x00\x00"
    for n, ch in enumerate(text):
        glyph = GLYPHS.get(ch, GLYPHS[" "])
        for cell, on in enumerate(glyph):
            if on != "1":
                continue
            gx, gy = cell % 3, cell // 3
            for dy in range(SCALE):
                for dx in range(SCALE):
                    x = (1 + 4 * n + gx) * SCALE + dx
                    y = (1 + gy) * SCALE + dy
                    if x < width and y < len(tile):
                        tile[y][3 * x : 3 * x + 3] = b"\xff\xff\xff"


def write_sheet(out, columns, tiles):
    """Tile (label, PNG path) pairs, COLUMNS a row, into the PNG OUT."""
    images = []
    for text, path in tiles:
        width, height, rows = png.read(path)
        rows = [bytearray(r) for r in rows]
        label(rows, width, str(text))
        images.append((width, height, rows))
    tw = max(t[0] for t in images)
    th = max(t[1] for t in images)
    cols = min(columns, len(images))
    nrows = (len(images) + cols - 1) // cols
    sw = cols * tw + (cols - 1) * GAP
    sh = nrows * th + (nrows - 1) * GAP
    sheet = [bytearray(bytes(GAP_RGB) * sw) for _ in range(sh)]
    for i, (width, height, rows) in enumerate(images):
        x0 = (i % cols) * (tw + GAP)
        y0 = (i // cols) * (th + GAP)
        for y in range(height):
            sheet[y0 + y][3 * x0 : 3 * (x0 + width)] = rows[y]
    png.write(out, sw, sh, sheet)


def main():
    if len(sys.argv) < 4:
        sys.exit(__doc__)
    tiles = [arg.partition("=")[::2] for arg in sys.argv[3:]]
    write_sheet(sys.argv[1], int(sys.argv[2]), tiles)


if __name__ == "__main__":
    main()
