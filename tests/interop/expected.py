"""Shared by the interop checks: the failure and comparison helpers, and what a ratbez document's curve is as one rational B-spline: the exporters' mapping, re-derived here
independently of the Rust code (degree elevation P'_i = i/(n+1) P_{i-1} + (1 - i/(n+1)) P_i on homogeneous
points, each segment's weights scaled so the shared end point keeps one weight, interior knots of
multiplicity p at the segment intervals)."""
import sys


def checks(prefix, tol):
    """`fail(msg)` (message on stderr, exit 1) and `near(a, b, scale, what)` (entries within tol·max(1, scale))."""

    def fail(msg):
        print(f"{prefix}: {msg}", file=sys.stderr)
        sys.exit(1)

    def near(a, b, scale, what):
        d = max(abs(x - y) for x, y in zip(a, b))
        if d > tol * max(1.0, scale):
            fail(f"{what}: {list(a)} vs {list(b)} (difference {d:.3e})")

    return fail, near


def elevate(h):
    n = len(h) - 1
    out = []
    for i in range(n + 2):
        a = i / (n + 1)
        prev = h[i - 1] if i > 0 else [0, 0, 0, 0]
        cur = h[i] if i <= n else [0, 0, 0, 0]
        out.append([a * p + (1 - a) * c for p, c in zip(prev, cur)])
    return out


def intervals(curve):
    """The parameter interval of each segment ratbez evaluates: a segment's own, or a B-spline's non-empty
    knot spans (its Bézier segments)."""
    if "bspline" in curve:
        b = curve["bspline"]
        p, n = b["degree"], len(b["points"])
        k = b["knots"]
        return [[k[i], k[i + 1]] for i in range(p, n) if k[i + 1] > k[i]]
    return [s.get("interval", [i, i + 1]) for i, s in enumerate(curve["segments"])]


def expected_bspline(curve):
    """A `bspline` curve is written as it is: its own degree, poles, weights and knots."""
    if "bspline" in curve:
        b = curve["bspline"]
        poles = [list(q) + [0.0] * (3 - len(q)) for q in b["points"]]
        return b["degree"], poles, list(b["weights"]), list(b["knots"])
    segs = curve["segments"]
    p = max(len(s["points"]) - 1 for s in segs)
    poles, weights, knots = [], [], []
    u = segs[0].get("interval", [0, 1])[0]
    knots += [u] * (p + 1)
    for k, s in enumerate(segs):
        pts = [list(q) + [0.0] * (3 - len(q)) for q in s["points"]]
        h = [[w * x for x in q] + [w] for q, w in zip(pts, s["weights"])]
        while len(h) - 1 < p:
            h = elevate(h)
        scale = weights[-1] / h[0][3] if k else 1.0
        if k:
            knots += [u] * p
        for q in h[1 if k else 0:]:
            poles.append([x / q[3] for x in q[:3]])
            weights.append(q[3] * scale)
        iv = s.get("interval", [k, k + 1])
        u += iv[1] - iv[0]
    knots += [u] * (p + 1)
    return p, poles, weights, knots
