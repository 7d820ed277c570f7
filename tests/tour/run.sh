#!/usr/bin/env bash
# The README's tour, run as written: every command of its ```sh blocks (under "A scenario of
# your own" and "A short tour", up to the "Speed" block), top to bottom, in a clean checkout.
#
#   tests/tour/run.sh [PATH_TO_MAGLAUNCH_CLI]
#
# The checkout is the repository's tracked files copied into a temporary directory (no
# out/, no target/: what a fresh clone holds). `cargo run --release --` runs the given
# binary (default: the release build under CARGO_TARGET_DIR or target/, built if missing),
# so the tour does not build the workspace a second time. A command must exit 0, or 1
# where its comment says `(exit 1)` (a failure event the tour shows on purpose).
set -uo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
cli="${1:-${CARGO_TARGET_DIR:-$root/target}/release/maglaunch}"
if [ ! -x "$cli" ]; then
    (cd "$root" && cargo build --release --locked -p maglaunch-cli) || exit 1
fi
cli="$(cd "$(dirname "$cli")" && pwd)/$(basename "$cli")"

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
(cd "$root" && git ls-files -z | xargs -0 tar -cf - 2>/dev/null) | tar -C "$work" -xf -
[ -f "$work/README.md" ] || { echo "FAILED: could not copy the checkout"; exit 1; }

# The commands: ```sh blocks between the two headings and the "Speed" paragraph.
commands="$(awk '
    /^## A scenario of your own/ { on = 1 }
    /^Speed \(not part of the tour/ { on = 0 }
    on && /^```sh/ { block = 1; next }
    block && /^```/ { block = 0; next }
    on && block && NF { print }
' "$work/README.md")"
count="$(grep -c . <<<"$commands")"
if [ "$count" -lt 40 ]; then
    echo "FAILED: only $count tour commands found in README.md (the headings moved?)"
    exit 1
fi

cd "$work"
n=0
while IFS= read -r line; do
    n=$((n + 1))
    case "$line" in
        "cargo run --release -- "*) ;;
        *) echo "FAILED: tour line $n is not a \`cargo run --release --\` command: $line"; exit 1 ;;
    esac
    expected=0
    if [[ "$line" == *"(exit 1)"* ]]; then expected=1; fi
    command="${line#cargo run --release -- }"
    started=$(date +%s.%N)
    output="$(bash -c "\"$cli\" $command" 2>&1 </dev/null)"
    status=$?
    took=$(echo "$(date +%s.%N) - $started" | bc)
    printf '%3d  exit %d  %6.2f s  %s\n' "$n" "$status" "$took" "${command%%#*}"
    if [ "$status" -ne "$expected" ]; then
        echo "FAILED: tour line $n exited $status (expected $expected): $line"
        echo "$output" | tail -20
        exit 1
    fi
done <<<"$commands"
if [ "$n" -ne "$count" ]; then
    echo "FAILED: $n of the $count tour commands ran"
    exit 1
fi
echo "PASSED: $n tour commands ran as written"
