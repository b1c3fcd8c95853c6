#!/usr/bin/env bash
# The test command: lists the system packages the tests need and installs those missing
# where that is allowed (.ci/install-deps, .ci/apt-install: root or passwordless sudo, and
# BLINN_PHONG_NO_INSTALL unset; otherwise it stops with the apt-get line to run), then runs
# `cargo test` with any arguments given.
set -euo pipefail
cd "$(dirname "$0")/.."
.ci/install-deps
exec cargo test "$@"
