#!/usr/bin/env bash
# Checks that a change moved no picture: renders a fixed set of scenes with an old and a
# new build and compares each pair with `blinn-phong compare --max-lsb 1`.
#
#   scripts/pictures-unchanged.sh OLD [NEW]
#   scripts/pictures-unchanged.sh --render BINARY DIR    (only render the set into DIR)
#
# OLD and NEW are each a `blinn-phong` binary, a git revision (built in a worktree under
# target/pictures-unchanged/) or a folder the --render form filled; NEW defaults to the
# working tree's release build. The comparison runs with NEW's binary (or the release build).
# The set: every scene in assets/scenes/ on every backend (gl, reference, analytic,
# legacy, and legacy Gouraud-shaded), and the bundled default scene in every shader set x
# shading x reflection (and both flat methods) on gl and reference, at 320x240. A backend that refuses a scene must
# refuse it in both builds; a picture that renders in one and not the other fails.
# Exit code 0 when every picture is within 1 LSB, 1 otherwise.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
work=$root/target/pictures-unchanged
mkdir -p "$work"

binary_for() { # OLD|NEW spec -> path of a binary
    local spec=$1 name=$2
    if [[ -x $spec && -f $spec ]]; then
        realpath "$spec"
        return
    fi
    local tree=$work/tree-$name
    rm -rf "$tree"
    git worktree remove --force "$tree" 2>/dev/null || true
    git worktree add --detach "$tree" "$spec" >&2
    (cd "$tree" && CARGO_TARGET_DIR=$work/target-$name cargo build --release --quiet >&2)
    git worktree remove --force "$tree" >&2
    echo "$work/target-$name/release/blinn-phong"
}


# One line per picture: NAME, then the render arguments.
pictures() {
    local scene backend
    for scene in assets/scenes/*.toml; do
        for backend in gl reference analytic legacy; do
            echo "$(basename "$scene" .toml)-$backend $scene --backend $backend --size 320x240"
        done
        # The fixed-function pipeline lights per vertex: each scene Gouraud-shaded too.
        echo "$(basename "$scene" .toml)-legacy-gouraud $scene --backend legacy --shading gouraud --size 320x240"
    done
    local set shading reflection
    for set in tutorial corrected fixed-function; do
        for shading in flat gouraud phong; do
            for reflection in phong blinn-phong; do
                for backend in gl reference; do
                    local args="--shaders $set --shading $shading --reflection $reflection"
                    echo "default-$set-$shading-$reflection-$backend $args --backend $backend --size 320x240"
                    if [[ $shading == flat && $set != fixed-function ]]; then
                        echo "default-$set-$shading-$reflection-geometry-$backend $args --flat-method geometry --backend $backend --size 320x240"
                    fi
                done
            done
        done
    done
}

render_all() { # binary outdir
    local bin=$1 out=$2 name args
    rm -rf "$out"
    mkdir -p "$out"
    while read -r name args; do
        # shellcheck disable=SC2086
        if ! "$bin" render $args -o "$out/$name.png" 2>"$out/$name.err"; then
            touch "$out/$name.refused"
        fi
    done < <(pictures)
}

if [[ ${1:-} == --render ]]; then
    render_all "$(realpath "$2")" "$3"
    exit
fi
if [[ $# -ge 2 && -x $2 && -f $2 ]]; then
    compare_bin=$(realpath "$2")
else
    cargo build --release --quiet
    compare_bin=$root/target/release/blinn-phong
fi
set_for() { # spec name -> folder of rendered pictures
    if [[ -d $1 ]]; then
        realpath "$1"
    else
        render_all "$(binary_for "$1" "$2")" "$work/$2"
        echo "$work/$2"
    fi
}
old=$(set_for "$1" old)
new=$(set_for "${2:-$compare_bin}" new)

failed=0 compared=0 refused=0
while read -r name _; do
    o=$old/$name n=$new/$name
    if [[ -e $o.refused && -e $n.refused ]]; then
        refused=$((refused + 1))
    elif [[ -e $o.refused || -e $n.refused ]]; then
        echo "FAIL $name: rendered by one build only: $(cat "$o.err" "$n.err")"
        failed=$((failed + 1))
    elif ! "$compare_bin" compare "$o.png" "$n.png" --max-lsb 1 >"$work/$name.compare" 2>&1; then
        echo "FAIL $name: $(tr '\n' ' ' <"$work/$name.compare")"
        failed=$((failed + 1))
    else
        compared=$((compared + 1))
    fi
done < <(pictures)
echo "pictures-unchanged: $compared within 1 LSB, $refused refused by both, $failed failed"
[[ $failed -eq 0 ]]
