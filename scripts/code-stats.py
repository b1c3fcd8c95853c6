#!/usr/bin/env python3
"""Counts what issue 11 bounds: lines per file before its tests, functions over 120
lines, and the library's `pub` items (crate-visible items, `pub(crate)` and narrower
excluded; fields and enum variants of public types not counted).

    python3 scripts/code-stats.py [--limit-file 700] [--limit-fn 120] [--list]

Exit code 1 when a file or a function is over its limit (so CI can keep them).
"""
import argparse
import pathlib
import re
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
PUB_ITEM = re.compile(
    r"^\s*pub\s+(?:unsafe\s+|const\s+|async\s+|extern\s+\"C\"\s+)*"
    r"(fn|struct|enum|const|static|trait|type|mod|use|union|macro)\b"
)
FN = re.compile(r"^\s*(?:pub(?:\([^)]*\))?\s+)?(?:const\s+|async\s+|unsafe\s+)*fn\s+(\w+)")


def before_tests(lines):
    """The lines before the file's test module (`#[cfg(test)]` then `mod ...`); a
    `#[cfg(test)]` on a single item (a test-only helper) does not end the file's code."""
    for i, line in enumerate(lines):
        if line.strip() == "#[cfg(test)]":
            rest = [l.strip() for l in lines[i + 1 :] if not l.strip().startswith("#[")]
            if rest and re.match(r"(pub(\([^)]*\))?\s+)?mod\s", rest[0]):
                return lines[:i]
    return lines


def functions(lines):
    """(name, first line, length) of each function with a body, by brace matching."""
    out = []
    for i, line in enumerate(lines):
        m = FN.match(line)
        if not m:
            continue
        depth, started = 0, False
        for j in range(i, len(lines)):
            text = re.sub(r'"(?:\\.|[^"\\])*"', '""', lines[j].split("//")[0])
            text = re.sub(r"'(?:\\.|[^'\\])'", "''", text)
            if not started and ";" in text and "{" not in text:
                break  # a declaration without a body
            depth += text.count("{") - text.count("}")
            started = started or "{" in text
            if started and depth <= 0:
                out.append((m.group(1), i + 1, j - i + 1))
                break
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--limit-file", type=int, default=700)
    ap.add_argument("--limit-fn", type=int, default=120)
    ap.add_argument("--list", action="store_true", help="list every file")
    args = ap.parse_args()
    total = code = pub = 0
    over_files, over_fns = [], []
    tests = sum(len(p.read_text().splitlines()) for p in (ROOT / "tests").rglob("*.rs"))
    unit_tests = 0
    for path in sorted((ROOT / "src").rglob("*.rs")):
        lines = path.read_text().splitlines()
        if (ROOT / "src" / "tests") in path.parents:
            unit_tests += len(lines)
            continue
        head = before_tests(lines)
        rel = path.relative_to(ROOT)
        total += len(lines)
        code += len(head)
        if str(rel) != "src/main.rs":
            pub += sum(1 for l in head if PUB_ITEM.match(l))
        if len(head) > args.limit_file:
            over_files.append((str(rel), len(head)))
        for name, at, n in functions(head):
            if n > args.limit_fn:
                over_fns.append((f"{rel}:{at} {name}", n))
        if args.list:
            print(f"{len(head):6} {rel}")
    print(
        f"src: {total} lines, {code} before tests; src/tests/: {unit_tests} lines; "
        f"tests/: {tests} lines"
    )
    print(f"public items (library): {pub}")
    print(f"files over {args.limit_file} lines before tests: {len(over_files)}")
    for f, n in sorted(over_files, key=lambda x: -x[1]):
        print(f"  {n:6} {f}")
    print(f"functions over {args.limit_fn} lines: {len(over_fns)}")
    for f, n in sorted(over_fns, key=lambda x: -x[1]):
        print(f"  {n:6} {f}")
    return 1 if over_files or over_fns else 0


if __name__ == "__main__":
    sys.exit(main())
