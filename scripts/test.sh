#!/usr/bin/env bash
# The test command: lists the system packages the tests need and installs those missing
# where that is allowed (.ci/install-deps, .ci/apt-install: root or passwordless sudo, and
# BLINN_PHONG_NO_INSTALL unset; otherwise it stops with the apt-get line to run), then runs
# `cargo test --release` with any arguments given: the release profile, so the tests reuse
# every dependency that the README's first command (`cargo run --release -- render`) built.
# `scripts/test.sh --features viewer` also runs the viewer's tests (tests/viewer.rs, on
# Xvfb: .ci/viewer-deps installs what they need), as CI does.
set -euo pipefail
cd "$(dirname "$0")/.."
.ci/install-deps
# The viewer's tests (the cargo feature `viewer`) run it on Xvfb: their packages too.
case " $* " in
*viewer* | *--all-features*) .ci/viewer-deps ;;
esac
exec cargo test --release "$@"
