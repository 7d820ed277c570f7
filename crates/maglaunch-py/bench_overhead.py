"""The Python layer's overhead on one run (a benchmark, not a test: it prints, never asserts).

    python crates/maglaunch-py/bench_overhead.py [REPEATS]

Times, in one sitting, the calm takeoff at its 1 kHz output three ways: the Rust run alone
(`_native.run`: build and integrate, rows kept in Rust), the full Python call
(`maglaunch.run`: the same, plus every channel as a numpy array and summary.json as a dict),
and the conversion alone. Medians of REPEATS (default 15), after one warm-up.
"""

import statistics
import sys
import time

import maglaunch
from maglaunch import _native


def median_s(f, repeats):
    f()
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def main():
    repeats = int(sys.argv[1]) if len(sys.argv) > 1 else 15
    sc = maglaunch.load("paper-takeoff-calm")
    data = _native.run(sc)
    rust = median_s(lambda: _native.run(sc), repeats)
    python = median_s(lambda: maglaunch.run(sc), repeats)
    convert = median_s(lambda: maglaunch.Run(data), repeats)
    print(f"paper-takeoff-calm, {len(data)} rows at 1 kHz, median of {repeats}:")
    print(f"  Rust run (_native.run)           {rust * 1e3:8.2f} ms")
    print(f"  Python call (maglaunch.run)      {python * 1e3:8.2f} ms")
    print(f"  of which arrays + summary dict   {convert * 1e3:8.2f} ms")
    print(f"  overhead of the Python layer     {100 * (python / rust - 1):8.1f} %  (target < 20 %)")


if __name__ == "__main__":
    main()
