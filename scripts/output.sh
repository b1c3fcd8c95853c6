# Shell helpers for the scripts that write reports or pictures (sourced by pictures.sh,
# tutorial.sh and benchmarks.sh, after they set `caller` to the directory they were run
# from and cd to the repository root).

# out_root NAME DIR: DIR made absolute against the caller's directory; with DIR empty, a
# new temporary folder, said on stderr (nothing is written into the repository unless
# asked: --out . updates it).
out_root() {
    local name=$1 dir=$2
    if [ -z "$dir" ]; then
        dir=$(mktemp -d "${TMPDIR:-/tmp}/blinn-phong-$name.XXXXXX")
        echo "$name: writing into $dir (--out DIR to choose; --out . updates the repository's)" >&2
    fi
    [[ $dir == /* ]] || dir=$caller/$dir
    echo "$dir"
}

# release_binary: the blinn-phong binary to run: $BLINN_PHONG (a path relative to the
# caller's directory, or a command name), else the release build, built first.
release_binary() {
    if [ -n "${BLINN_PHONG:-}" ]; then
        local bin=$BLINN_PHONG
        [[ $bin == /* || $bin != */* ]] || bin=$caller/$bin
        echo "$bin"
    else
        cargo build --release --quiet >&2
        echo "$PWD/target/release/blinn-phong"
    fi
}
