#!/usr/bin/env bash
# The true minimum Rust version: the highest `rust-version` over the packages the build
# resolves (cargo metadata's resolve nodes, for this machine's target), printed; exit 1,
# with one line naming both versions, when Cargo.toml's `rust-version` is lower.
set -euo pipefail
cd "$(dirname "$0")/.."

host=$(rustc -vV | sed -n 's/^host: //p')
cargo metadata --format-version 1 --locked --filter-platform "$host" | python3 -c '
import json, sys

meta = json.load(sys.stdin)
def key(v):
    parts = [int(p) for p in v.split(".")]
    return tuple(parts + [0] * (3 - len(parts)))
packages = {p["id"]: p for p in meta["packages"]}
root = packages[meta["resolve"]["root"]]
used = [packages[n["id"]] for n in meta["resolve"]["nodes"] if n["id"] != root["id"]]
versioned = [p for p in used if p.get("rust_version")]
top = max(versioned, key=lambda p: key(p["rust_version"]))
need = top["rust_version"]
who = top["name"] + " " + top["version"]
declared = root.get("rust_version")
if declared is None or key(declared) < key(need):
    print(f"msrv: Cargo.toml has rust-version = \"{declared}\", but {who} needs {need}", file=sys.stderr)
    sys.exit(1)
print(f"minimum Rust version: {need} ({who}); Cargo.toml says {declared}")
'
