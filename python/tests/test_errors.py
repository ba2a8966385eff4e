"""Every error path raises the right exception with a message naming the element and the value."""

import math

import numpy as np
import pytest

import ratbez


@pytest.mark.parametrize(
    "make, match",
    [
        (lambda: ratbez.RationalBezier([[0, 0], [1, math.nan]]), "point 1 is not finite"),
        (lambda: ratbez.RationalBezier([[0, 0], [1, 1]], [1, -1]), r"weights\[1\].*weight is -1"),
        (lambda: ratbez.RationalBezier([[0, 0], [1, 1]], [1, 0]), "weight"),
        (lambda: ratbez.RationalBezier([[0, 0], [1, 1]], [1, 1, 1]), "2 control points but 3 weights"),
        (lambda: ratbez.RationalBezier([[0, 0, 0, 0], [1, 1, 1, 1]]), r"shape \(n, 2\) or \(n, 3\)"),
        (lambda: ratbez.RationalBezier([]), None),
        (lambda: ratbez.RationalBezier([[0, 0], [1, 1]], interval=(1, 1)), "interval"),
        (lambda: ratbez.BSplineCurve(3, [0, 0, 0, 0, 1, 1, 1], [[0, 0], [1, 1], [2, 0], [3, 1]]), "knot"),
        (lambda: ratbez.BSplineCurve(2, [0, 0, 0, 0.5, 0.4, 1, 1, 1], [[0, 0], [1, 1], [2, 0], [3, 1], [4, 0]]), "knots must not decrease"),
        (lambda: ratbez.TensorPatch([[[0, 0, 0]]]), None),
        (lambda: ratbez.TrianglePatch(2, [[0, 0, 0]] * 5), None),
        (lambda: ratbez.CompositeCurve([ratbez.RationalBezier([[0, 0], [1, 0]]), ratbez.RationalBezier([[2, 0], [3, 0]])]), None),
        (lambda: ratbez.CompositeCurve([1, 2]), "not a RationalBezier"),
    ],
)
def test_bad_geometry_is_a_value_error(make, match):
    with pytest.raises(ValueError, match=match):
        make()


def seg():
    return ratbez.RationalBezier([[0, 0], [1, 2], [3, 2], [4, 0]])


@pytest.mark.parametrize(
    "call, match",
    [
        (lambda: ratbez.fair(seg(), criterion="smoothest"), "unknown criterion"),
        (lambda: ratbez.fair(seg(), criterion="plate"), "unknown criterion"),
        (lambda: ratbez.fair(seg(), alpha=-1), "alpha"),
        (lambda: ratbez.fair(seg(), alpha=0, beta=0), r"α \+ β"),
        (lambda: ratbez.fair(seg(), criterion="bending-integral", alpha=0.5), "has no α, β"),
        (lambda: ratbez.fair(seg(), at=(0.8, 0.2)), "0 < a < b < 1"),
        (lambda: ratbez.fair(seg(), at="ends"), "pair"),
        (lambda: ratbez.fair(seg(), weight_bounds=(2, 1)), "weight_bounds"),
        (lambda: ratbez.fair(seg(), weight_bounds="loose"), "weight_bounds"),
        (lambda: ratbez.fair(seg(), fixed=[7]), "weight index 7"),
        (lambda: ratbez.fair(ratbez.BSplineCurve(3, [0, 0, 0, 0, 1, 2, 2, 2, 2], [[0, 0], [1, 1], [2, 0], [3, 1], [4, 0]]), fixed=[5]), "weight index 5"),
        (lambda: ratbez.fair(seg(), g2=True), "g2"),
        (lambda: ratbez.fair(seg(), max_iters=0), "max_iters"),
        (lambda: ratbez.fair("a curve"), "must be a RationalBezier"),
        (lambda: ratbez.fair(ratbez.TensorPatch(np.zeros((3, 3, 3)) + np.arange(3)[:, None, None]), criterion="stiffness"), "triangle"),
        (lambda: ratbez.fair(ratbez.BSplineCurve(3, [0, 0, 0, 0, 1, 2, 2, 2, 2], [[0, 0], [1, 1], [2, 0], [3, 1], [4, 0]]), g2=True), "g2"),
        (lambda: ratbez.fair_many([seg(), "x"]), r"curves\[1\]"),
        (lambda: seg().eval(1.5), r"t = 1.5 is outside the domain \[0, 1\]"),
        (lambda: seg().eval(math.nan), "outside the domain"),
        (lambda: seg().eval("half"), "number or a 1-D array"),
        (lambda: seg().derivative(0.5, 99), "order"),
        (lambda: seg().comb(0), "samples"),
        (lambda: seg().split(2.0), None),
        (lambda: seg().arclength(0), "tol"),
        (lambda: ratbez.Document.from_json('{"ratbez": 1, "curves": [{"name": "a", "segments": [{"points": [[0,0],[1,1]], "weights": [1, -2]}]}]}'), r'curves\[0\] "a"'),
        (lambda: ratbez.import_cad("drawing.xyz"), "unknown file format"),
        (lambda: ratbez.analyse(ratbez.TensorPatch(np.random.rand(2, 2, 3))), "takes a curve"),
    ],
)
def test_bad_settings_are_value_errors(call, match):
    with pytest.raises(ValueError, match=match):
        call()


def test_missing_files_are_os_errors(tmp_path):
    with pytest.raises(OSError):
        ratbez.Document.load(tmp_path / "missing.json")
    with pytest.raises(OSError):
        ratbez.import_cad(tmp_path / "missing.step")


def test_fairing_error_is_exported():
    assert issubclass(ratbez.FairingError, RuntimeError)


def test_random_input_never_crashes():
    """Random shapes, values and settings: only ValueError (or a result), never a panic or a crash."""
    rng = np.random.default_rng(11)
    specials = [0.0, -1.0, 1e308, -1e308, math.inf, math.nan, 1e-308]
    for _ in range(400):
        n = int(rng.integers(1, 8))
        d = int(rng.choice([1, 2, 3, 4]))
        pts = rng.standard_normal((n, d)) * 10.0 ** rng.integers(-5, 5)
        w = rng.random(n) * 3
        if rng.random() < 0.3:
            pts.flat[rng.integers(pts.size)] = rng.choice(specials)
        if rng.random() < 0.3:
            w[rng.integers(n)] = rng.choice(specials)
        try:
            s = ratbez.RationalBezier(pts, w)
        except ValueError:
            continue
        crit = str(rng.choice(["stiffness", "stiffness-integral", "bending", "bending-integral"]))
        try:
            faired, r = ratbez.fair(s, criterion=crit)
            assert isinstance(r.after, float)
            s.eval(np.linspace(0, 1, 5))
            s.curvature(0.5)
            s.comb(4, 1.0)
            ratbez.analyse(s)
        except (ValueError, ratbez.FairingError):
            pass
