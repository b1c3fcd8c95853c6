#!/usr/bin/env python3
"""llvmpipe against softpipe on the bundled scenes: the figures behind `check`'s defaults.

Renders every scene of assets/scenes/ (at its own size) twice through `blinn-phong render`,
once on Mesa's llvmpipe and once with GALLIUM_DRIVER=softpipe, compares the two PNGs with
`blinn-phong compare A.png B.png --background R,G,B --json` (the scene's background marks the
uncovered pixels, as `check` does) and prints a Markdown table, one row per scene, and the
largest value of each metric. docs/CHECK.md quotes its output.

    cargo build --release && python3 scripts/driver-tolerances.py [--bin PATH] [--size WxH]
        [--exclude STEM]...
"""

import argparse
import json
import os
import pathlib
import struct
import subprocess
import sys
import tempfile
import tomllib

ROOT = pathlib.Path(__file__).resolve().parent.parent
METRICS = [
    ("max_abs_lsb", "max LSB", "{:d}"),
    ("share_over_1_lsb", "share > 1 LSB", "{:.6f}"),
    ("share_over_2_lsb", "share > 2 LSB", "{:.6f}"),
    ("rmse_lsb", "RMSE (LSB)", "{:.4f}"),
    ("flip_mean", "FLIP mean", "{:.6f}"),
    ("coverage_mismatches", "coverage mismatches", "{:d}"),
]


def unorm8(value):
    """The scene's f32 colour channel as the renderer writes it (round half away from 0)."""
    f32 = struct.unpack("f", struct.pack("f", value))[0]
    return int(min(max(f32, 0.0), 1.0) * 255.0 + 0.5)


def background(scene):
    with open(scene, "rb") as f:
        table = tomllib.load(f)
    colour = table.get("output", {}).get("background", [0.0, 0.0, 0.0])
    return ",".join(str(unorm8(c)) for c in colour)


def render(binary, scene, out, driver, size):
    env = dict(os.environ)
    env.pop("GALLIUM_DRIVER", None)
    if driver != "llvmpipe":
        env["GALLIUM_DRIVER"] = driver
    args = [binary, "--device", "software", "render", str(scene), "-o", str(out)]
    if size:
        args += ["--size", size]
    subprocess.run(args, env=env, check=True, cwd=ROOT)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--bin", default=str(ROOT / "target/release/blinn-phong"))
    parser.add_argument("--size", help="render every scene at WxH instead of its own size")
    parser.add_argument("--exclude", action="append", default=[], metavar="STEM",
                        help="list this scene but leave it out of the largest values")
    args = parser.parse_args()
    scenes = sorted((ROOT / "assets/scenes").glob("*.toml"))
    rows, worst = [], {}
    with tempfile.TemporaryDirectory() as tmp:
        for scene in scenes:
            a = pathlib.Path(tmp) / f"{scene.stem}-llvmpipe.png"
            b = pathlib.Path(tmp) / f"{scene.stem}-softpipe.png"
            render(args.bin, scene, a, "llvmpipe", args.size)
            render(args.bin, scene, b, "softpipe", args.size)
            out = subprocess.run(
                [args.bin, "compare", str(a), str(b), "--background", background(scene),
                 "--json"],
                check=True, capture_output=True, text=True,
            )
            m = json.loads(out.stdout)
            rows.append((scene.stem, m))
            if scene.stem in args.exclude:
                continue
            for key, _, _ in METRICS:
                worst[key] = max(worst.get(key, 0), m[key])
    print("| scene | " + " | ".join(h for _, h, _ in METRICS) + " |")
    print("|---|" + "---:|" * len(METRICS))
    for stem, m in rows:
        if stem in args.exclude:
            stem += " (excluded)"
        print(f"| {stem} | " + " | ".join(f.format(m[k]) for k, _, f in METRICS) + " |")
    print("| **largest** | " + " | ".join(f.format(worst[k]) for k, _, f in METRICS) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
