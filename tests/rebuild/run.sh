#!/usr/bin/env bash
# Two cargo builds in a row: the second must compile nothing.
#
#   tests/rebuild/run.sh
#
# The library's build script asks git for the commit and whether the tree is dirty, and
# reruns when `.git/index` changes. A `git status` that rewrites the index (it does when the
# index's stat cache is stale: after a clone, or after a file was touched) would make every
# next cargo command rebuild the library: minutes on 2 cores. So this makes the cache stale
# (a tracked file touched, its content unchanged) and the index newer (as any `git add`
# does), builds once (the build script reruns, legitimately), then builds again and fails if
# anything compiles.
set -euo pipefail
cd "$(dirname "$0")/../.."
touch README.md .git/index
cargo build --locked -p maglaunch-cli 2>&1 | grep -E "Compiling|Finished" || true
second="$(cargo build --locked -p maglaunch-cli 2>&1)"
if grep -q "Compiling" <<<"$second"; then
    echo "FAILED: the second build compiled again:"
    grep "Compiling" <<<"$second"
    exit 1
fi
echo "PASSED: the second build compiled nothing"
