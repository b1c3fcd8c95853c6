"""The corpus report: scripts/corpus.sh's results (one row a file) to CORPUS.md and contact sheets.

    python3 scripts/corpus/report.py --results RESULTS.tsv --packages packages.tsv --out DIR
        --command "scripts/corpus.sh ..." --started EPOCH --fetched EPOCH [--up-from-info]

RESULTS.tsv, tab-separated, one row a file in the table's order: n, package, path, judged,
heldout, reason (the last four from judged.tsv), state (rendered, refused or unfetched),
detail (the `framing` line, the error, or why the package was not fetched), triangles, the
`up:` axis and reason `info` prints, the up axis `render` drew with, the PNG, the PNG of the
same view drawn with scripts/corpus/neutral.toml's material and texture in place of the file's, lit by the
ambient term alone (empty where the tutorial set refused it), and that view fully lit.
Here the PNGs are measured for `lit` (lit.py), each file is judged upright or not, counted,
and written out: CORPUS.md and corpus-N.png (48 tiles each, eight a row, numbered).
"""

import argparse
import os
import sys
import time

sys.dont_write_bytecode = True  # nothing written beside the script
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import lit  # noqa: E402
import sheet  # noqa: E402

FIELDS = "n package path judged heldout reason state detail triangles info_up info_reason drawn_up png ambient neutral"
PER_SHEET = 48
COLUMNS = 8
REGISTRY = {"debian": "Debian {}", "pypi-sdist": "PyPI {} (sdist)", "pypi-wheel": "PyPI {} (wheel)", "npm": "npm {}"}


def read_tsv(path, names):
    rows = []
    with open(path, encoding="utf-8") as f:
        for line in f:
            line = line.rstrip("\n")
            if not line or line.startswith("#"):
                continue
            values = line.split("\t")
            values += [""] * (len(names) - len(values))
            rows.append(dict(zip(names, values)))
    return rows


def cell(text):
    """Text for a Markdown table cell."""
    return text.replace("|", "\\|") if text else "-"


class File:
    """One corpus file: its results and the verdicts on each count."""

    def __init__(self, row, packages):
        self.__dict__.update(row)
        self.model = self.judged != "-"
        # "fresh": held out too, and added after the up-axis rules were last changed, judged
        # before any rule was changed again (judged.tsv's header).
        self.held = self.heldout in ("yes", "fresh")
        self.gltf = self.path.lower().endswith((".gltf", ".glb"))
        self.axis = self.model and self.judged != "any"
        self.rendered = self.state == "rendered"
        self.framed = self.rendered and self.detail.endswith(": framed")
        self.pixels, self.bright, self.reached = (0, 0.0, None)
        if self.rendered:
            self.pixels, self.bright, _ = lit.measure(self.png, (0, 0, 0))
            if self.neutral and self.ambient:
                _, _, self.reached = lit.measure(self.neutral, (0, 0, 0), self.ambient)
        self.lit = self.model and self.rendered and lit.is_lit(self.pixels, self.bright, self.reached)
        # The cross-check: brightness alone, as the verdict was before the ambient picture.
        self.bright_lit = self.model and self.rendered and lit.is_lit(self.pixels, self.bright)
        self.upright = self.model and self.rendered and self.right(self.drawn_up)
        pkg = packages.get(self.package, {})
        name = f"{self.package} {pkg.get('version', '?')}"
        self.source = REGISTRY.get(pkg.get("registry"), "{}").format(name)

    def right(self, axis):
        """Whether `axis` (`+y`, ...) was judged right: one of the judged axes, or any."""
        return self.judged == "any" or axis in self.judged.split(",")

    def row(self):
        base = os.path.basename(self.path.split("!")[-1])
        held = {"yes": " (held out)", "fresh": " (held out, fresh)"}.get(self.heldout, "")
        where = "` → `".join(self.path.split("!"))
        up = self.info_up + (f" ({self.info_reason})" if self.info_reason else "") if self.info_up else "-"
        if self.rendered and self.drawn_up and self.drawn_up != self.info_up:
            up = f"{self.drawn_up} (what render drew; info: {up})"
        no = "**no**" if self.model else "-"
        if self.rendered:
            coverage = self.detail.split(" bbox")[0]
            framed = f"yes, {coverage}" if self.framed else f"no: {self.detail.rsplit(': ', 1)[-1]}, {coverage}"
            reached = "no ambient picture" if self.reached is None else f"reached {100 * self.reached:.0f}%"
            share = f"{reached}, bright {100 * self.bright:.0f}%"
            lit_cell = "-" if not self.model else (f"yes, {share}" if self.lit else f"**no**, {share}")
            upright = "-" if not self.model else ("yes" if self.upright else "**no**")
        elif self.state == "refused":
            framed, lit_cell, upright = f"refused: {self.detail}", no, no
        else:
            framed, lit_cell, upright = f"not fetched: {self.detail}", no, no
            up = "-"
        cells = [self.n, base + held, f"{self.source}, `{where}`", self.triangles, up,
                 f"{self.judged}: {self.reason}", framed, upright, lit_cell]
        return "| " + " | ".join(cell(c) for c in cells) + " |"


def share(files, test, of):
    chosen = [f for f in files if of(f)]
    count = sum(1 for f in chosen if test(f))
    return f"{count} of {len(chosen)}" + (f" ({100 * count // len(chosen)}%)" if chosen else "")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--results", required=True)
    parser.add_argument("--packages", required=True)
    parser.add_argument("--out", required=True)
    parser.add_argument("--command", required=True)
    parser.add_argument("--started", type=int, required=True)
    parser.add_argument("--fetched", type=int, required=True)
    parser.add_argument("--size", default="192x144")
    parser.add_argument("--up-from-info", action="store_true")
    args = parser.parse_args()

    packages = {p["name"]: p for p in read_tsv(args.packages, ["name", "registry", "version", "wheel"])}
    files = [File(r, packages) for r in read_tsv(args.results, FIELDS.split())]

    tiles = [(f.n, f.png) for f in files if f.rendered]
    for name in os.listdir(args.out):
        if name.startswith("corpus-") and name.endswith(".png"):
            os.remove(os.path.join(args.out, name))
    sheets = []
    for i in range(0, len(tiles), PER_SHEET):
        name = f"corpus-{i // PER_SHEET + 1}.png"
        sheet.write_sheet(os.path.join(args.out, name), COLUMNS, tiles[i : i + PER_SHEET])
        sheets.append(name)

    seconds = int(time.time()) - args.started
    fetch = args.fetched - args.started
    held = sorted({f.package for f in files if f.heldout == "yes"})
    fresh = sorted({f.package for f in files if f.heldout == "fresh"})
    everything = [lambda f: True, lambda f: not f.gltf, lambda f: f.held, lambda f: f.heldout == "fresh"]

    def count(test):
        return " | ".join(str(sum(1 for f in files if s(f) and test(f))) for s in everything)

    def line(label, test, of):
        return f"| {label} | " + " | ".join(share(files, test, lambda f, s=s: s(f) and of(f)) for s in everything) + " |"

    up_how = (
        ", with `--up` set to the axis `blinn-phong info FILE` prints on its `up:` line"
        if args.up_from_info
        else " and no `--up`: the binary's own default"
    )
    out = [
        "# The corpus: real models, framed, upright and lit",
        "",
        f"Generated by `{args.command}`: {len(files)} model files from {len(packages)} Debian, PyPI",
        "and npm packages (none written on this project; each package pinned to a version in",
        f"`scripts/corpus/packages.tsv`), each rendered at {args.size} with `blinn-phong render --mesh FILE`",
        f"(the camera fitted to the model){up_how}.",
        f"This run took {seconds} s on a 2-core machine: {fetch} s to fetch and unpack the packages",
        f"(nothing to do when the cache holds them), {seconds - fetch} s to render and measure.",
        "",
        "- **rendered**: `render` wrote a PNG; a refused file shows the one-line error it gives.",
        "- **framed**: `blinn-phong framing` on the PNG: the pixels that are not the background",
        "  cover at most 80% of the image, and at least 10% of it or (a thin model) span half its",
        "  width or height; none is on its border.",
        "- **upright**: rendered, and the up axis `render` drew with (the fitted camera's up, which",
        "  `render --verbose` prints; `info`'s `up:` line and its reason are shown beside it where",
        "  they differ) is one that a person judged right from renders with `--up +y` and `--up +z`",
        "  side by side (`scripts/corpus.sh --judge`): the `judged` column, kept as data in",
        "  `scripts/corpus/judged.tsv` with the reason (`any`: a model without a meaningful up,",
        "  such as a sphere; `-`: a file with nothing to draw).",
        f"- **lit**: rendered, and `scripts/corpus/lit.py`: the light reaches at least {lit.MIN_SHARE:.0%}",
        "  of the model's pixels (those not the black background), a pixel being reached where its",
        f"  largest channel is at least {lit.REACH:g} times that of the same pixel in the same view lit by the",
        f"  ambient term alone (`render --shaders tutorial --terms ambient`) and {lit.REACH_LSB} above it. Both",
        "  pictures are drawn with one material and a white texture in place of the file's (`render",
        "  scripts/corpus/neutral.toml --mesh FILE`: the file's geometry, normals and vertex",
        "  colours), so that the ratio does not depend on the model's colours: a file whose",
        "  material reflects much more ambient than diffuse light (Blender writes `Ka 1` whatever",
        "  its `Kd`) or whose texture is black would read as unlit. A",
        "  surface the light does not reach shows the ambient term alone, and that is all a mesh",
        "  with inward normals or a surface seen from its unlit side shows. Where the",
        "  tutorial set refuses the model (cut-out textures, point clouds without normals) there is",
        f"  no ambient picture and the share of the tile brighter than {lit.LEVEL} decides (`bright`, shown for",
        "  every file as a cross-check: a white surface lit by the ambient term alone is 26).",
        "",
        "Upright and lit count the files that hold a model (judged other than `-`); a file whose",
        "package could not be fetched counts as neither rendered, framed, upright nor lit. The files",
        f"marked held out (whole packages: {', '.join(held + fresh)})",
        "are kept apart to check that an up-axis rule tuned on the others generalizes; of them,",
        f"those marked fresh ({', '.join(fresh) or 'none'}) were added after the rules were",
        "last changed and judged before any rule was changed again: the rules had never seen them.",
        "glTF files are +Y up by the format's specification, so no rule decides their up axis.",
        "",
        "| | all files | not glTF | held out | fresh |",
        "|---|---|---|---|---|",
        f"| files | {count(lambda f: True)} |",
        f"| hold a model | {count(lambda f: f.model)} |",
        line("rendered", lambda f: f.rendered, lambda f: True),
        line("framed", lambda f: f.framed, lambda f: True),
        line("upright", lambda f: f.upright, lambda f: f.model),
        line("upright, of those with an up (judged other than `any`)", lambda f: f.upright, lambda f: f.axis),
        line("for comparison: a fixed +Y (f3d's default `--up +Y`) right, rendered or not",
             lambda f: f.right("+y"), lambda f: f.model),
        line("for comparison: a fixed +Z right, rendered or not", lambda f: f.right("+z"), lambda f: f.model),
        line("for comparison: the format's convention alone (STL +Z, others +Y) right, rendered or not",
             lambda f: f.right("+z" if f.path.lower().endswith(".stl") else "+y"), lambda f: f.model),
        line("lit", lambda f: f.lit, lambda f: f.model),
        line("lit by brightness alone (the cross-check)", lambda f: f.bright_lit, lambda f: f.model),
        "",
        "The rendered files are tiled in " + ", ".join(f"[{s}]({s})" for s in sheets) + ",",
        "eight a row, each tile numbered with its row in the table:",
        "",
    ]
    out += [f"![the corpus, {s[:-4]}]({s})" for s in sheets]
    out += [
        "",
        "| # | file | source (registry, package, version; path in it) | triangles | up (reason) | judged | framed | upright | lit |",
        "|---:|---|---|---:|---|---|---|---|---|",
    ]
    out += [f.row() for f in files]
    with open(os.path.join(args.out, "CORPUS.md"), "w", encoding="utf-8") as f:
        f.write("\n".join(out) + "\n")
    counts = [sum(getattr(f, k) for f in files) for k in ("rendered", "framed", "upright", "lit")]
    print(
        f"corpus: wrote {args.out}/CORPUS.md and {len(sheets)} contact sheets in {seconds} s: "
        "{} of {} rendered, {} framed, {} upright, {} lit".format(counts[0], len(files), *counts[1:])
    )


if __name__ == "__main__":
    main()
