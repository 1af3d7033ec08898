#!/usr/bin/env bash
# The project's test command (the README's second set-up command; .ci/run calls it).
# 1. the whole workspace's tests (debug build, optimised numeric crates);
# 2. the statistical checks that are only meaningful optimised, in release mode.
set -euo pipefail
cd "$(dirname "$0")/.."

cargo test --workspace --no-fail-fast

# Release-only statistical tests (gated with cfg(not(debug_assertions)) in their crates).
for t in $(cat scripts/release-tests.txt 2>/dev/null | grep -v '^#' || true); do
    pkg=${t%%:*}; test=${t#*:}
    cargo test --release -p "$pkg" --test "$test"
done
