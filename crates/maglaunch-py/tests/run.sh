#!/usr/bin/env bash
# The Python package's tests, as a user installs it: a fresh virtual environment with
# maturin and pytest from PyPI, the wheel built with maturin, installed, then pytest.
#
#   crates/maglaunch-py/tests/run.sh [PATH_TO_MAGLAUNCH_CLI]
#
# The CLI binary (default: the release build under CARGO_TARGET_DIR or target/) is what the
# tests compare the Python results with; it is built first if it is missing.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
root="$(cd "$here/../.." && pwd)"
cli="${1:-${CARGO_TARGET_DIR:-$root/target}/release/maglaunch}"
if [ ! -x "$cli" ]; then
    (cd "$root" && cargo build --release --locked -p maglaunch-cli)
fi
cli="$(cd "$(dirname "$cli")" && pwd)/$(basename "$cli")"

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
python3 -m venv "$work/venv"
py="$work/venv/bin/python"
"$py" -m pip install --quiet --disable-pip-version-check \
    "maturin==1.16.0" "pytest>=8,<10" "numpy>=1.21" "pandas>=1.3" "matplotlib>=3.5" \
    "jsonschema>=4.18,<5" "pyarrow>=12" "tomli>=2; python_version < '3.11'"
echo "== building the wheel (maturin build --release)"
(cd "$root" && "$work/venv/bin/maturin" build --release --locked --manifest-path "$here/Cargo.toml" \
    --interpreter "$py" --out "$work/wheels")
"$py" -m pip install --quiet --disable-pip-version-check "$work"/wheels/maglaunch-*.whl
echo "== pytest (against $cli)"
cd "$work"   # not the source tree: the tests import the installed package
MAGLAUNCH_CLI="$cli" "$py" -m pytest -q -p no:cacheprovider "$here/tests"
echo "== examples/notebook_takeoff.py (as a plain script)"
MPLBACKEND=Agg "$py" "$root/examples/notebook_takeoff.py" "$work/notebook"
for f in takeoff.png margin_histogram.png; do
    [ -s "$work/notebook/$f" ] || { echo "the example wrote no $f"; exit 1; }
done
echo "== the Python layer's overhead (a benchmark: printed, not asserted)"
"$py" "$here/bench_overhead.py" 10
