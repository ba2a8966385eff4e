"""Time `ratbez.fair_many` on the Rust batch bench's 10,000 quintic arches, and `import ratbez`.

The segments are those of `benches/batch.rs` ("batch 10000 quintics: solve", `fair_curve_with` on rayon's
pool): the same points and weights, generated here by the same formula. Run it beside the Rust bench, in
one command, so both see the same machine:

    cargo bench --bench batch -- "batch 10000 quintics: solve" && python3 python/benches/fair_many.py
"""

import statistics
import subprocess
import sys
import time

import ratbez

ARCH = [(-4.0, 1.0), (-4.0, 3.0), (-1.5, 4.0), (1.5, 4.0), (4.0, 3.0), (4.0, 1.0)]


def quintic_arches(n):
    """tests/common/fixtures.rs `quintic_arches`: n quintics end to end, alternately up and down."""
    out = []
    for k in range(n):
        s = 1.0 if k % 2 == 0 else -1.0
        points = [[x + 8.0 * k, 1.0 + s * (y - 1.0)] for x, y in ARCH]
        weights = [1.0 + 0.1 * ((k * 7 + i * 3) % 5) for i in range(6)]
        out.append(ratbez.RationalBezier(points, weights, interval=(k, k + 1)))
    return out


def best_of(f, runs):
    """Best and median seconds of `runs` calls, and the median seconds of dropping a call's result (timed
    apart: the result lives until the clock has stopped)."""
    times, drops = [], []
    for _ in range(runs):
        t = time.perf_counter()
        result = f()
        times.append(time.perf_counter() - t)
        t = time.perf_counter()
        del result
        drops.append(time.perf_counter() - t)
    return min(times), statistics.median(times), statistics.median(drops)


def main():
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 10_000
    segments = quintic_arches(n)
    results = ratbez.fair_many(segments)
    assert all(r.local_minimum for _, r in results), "every arch reaches a verified minimum"
    lo, med, drop = best_of(lambda: ratbez.fair_many(segments), 15)
    print(f"fair_many {n} quintics: best {lo * 1e3:.1f} ms, median {med * 1e3:.1f} ms; dropping the result {drop * 1e3:.1f} ms")
    curve = ratbez.CompositeCurve(segments)
    lo, med, drop = best_of(lambda: ratbez.fair(curve), 15)
    print(f"fair(CompositeCurve of {n} quintics): best {lo * 1e3:.1f} ms, median {med * 1e3:.1f} ms")
    imports = []
    for _ in range(5):
        t = subprocess.run(
            [sys.executable, "-c", "import numpy, time; t = time.perf_counter(); import ratbez; print(time.perf_counter() - t)"],
            check=True, capture_output=True, text=True,
        )
        imports.append(float(t.stdout))
    print(f"import ratbez (numpy already imported): best {min(imports) * 1e3:.1f} ms, median {statistics.median(imports) * 1e3:.1f} ms")


if __name__ == "__main__":
    main()
