"""Curves through Python: shapes, dtypes and values against analytic answers and finite differences."""

import math

import numpy as np
import pytest

import ratbez


def test_shapes_and_dtypes(fig14, quarter_circle):
    assert fig14.points.shape == (5, 3) and fig14.points.dtype == np.float64
    assert fig14.weights.shape == (5,) and fig14.degree == 4 and fig14.dim == 3
    assert quarter_circle.dim == 2 and quarter_circle.points.shape == (3, 2)
    assert quarter_circle.eval(0.5).shape == (2,)
    assert quarter_circle.eval(np.linspace(0, 1, 7)).shape == (7, 2)
    assert quarter_circle.eval([0.0, 1.0]).shape == (2, 2)
    assert isinstance(quarter_circle.curvature(0.3), float)
    assert quarter_circle.curvature(np.linspace(0, 1, 5)).shape == (5,)
    assert fig14.derivative(np.array([0.1, 0.2]), 2).shape == (2, 3)


def test_the_quarter_circle_is_exact(quarter_circle):
    t = np.linspace(0, 1, 11)
    p = quarter_circle.eval(t)
    assert np.allclose(np.hypot(p[:, 0], p[:, 1]), 1.0, atol=1e-14)
    assert np.allclose(quarter_circle.curvature(t), 1.0, atol=1e-12)
    assert quarter_circle.arclength() == pytest.approx(math.pi / 2, rel=1e-12)
    f = quarter_circle.frame(0.5)
    assert np.allclose(f["normal"], -np.array([1, 1]) / math.sqrt(2), atol=1e-12)  # towards the centre
    assert np.allclose(f["binormal"], [0, 0, 1], atol=1e-12)  # counter-clockwise
    assert f["curvature"] == pytest.approx(1.0)


def test_derivatives_match_finite_differences(fig14):
    h = 1e-5
    for t in [0.2, 0.5, 0.83]:
        fd1 = (fig14.eval(t + h) - fig14.eval(t - h)) / (2 * h)
        fd2 = (fig14.eval(t + h) - 2 * fig14.eval(t) + fig14.eval(t - h)) / h**2
        assert np.allclose(fig14.derivative(t), fd1, rtol=1e-8, atol=1e-8)
        assert np.allclose(fig14.derivative(t, 2), fd2, rtol=1e-4, atol=1e-4)


def test_split_and_elevate_keep_the_curve(fig14):
    left, right = fig14.split(0.3)
    s = np.linspace(0, 1, 9)
    assert np.allclose(left.eval(s), fig14.eval(0.3 * s), atol=1e-13)
    assert np.allclose(right.eval(s), fig14.eval(0.3 + 0.7 * s), atol=1e-13)
    up = fig14.elevate()
    assert up.degree == 5 and np.allclose(up.eval(s), fig14.eval(s), atol=1e-13)


def test_comb_teeth_have_the_curvature_as_length(quarter_circle):
    base, tips = quarter_circle.comb(8, 0.5)
    assert base.shape == tips.shape == (9, 2)
    assert np.allclose(np.linalg.norm(tips - base, axis=1), 0.5, atol=1e-12)  # κ = 1
    assert np.allclose(np.linalg.norm(tips, axis=1), 0.5, atol=1e-12)  # towards the centre


def test_composite_uses_the_global_parameter(wave):
    a, b = wave.segments
    assert wave.domain == (0.0, 2.0) and len(wave) == 2
    assert np.allclose(wave.eval(1.25), b.eval(0.25))
    # d/du on the second segment (interval length 1) is d/dt.
    assert np.allclose(wave.derivative(0.5), a.derivative(0.5))
    assert list(wave.knots) == [0.0, 1.0, 2.0]


def test_bspline_matches_its_segments():
    b = ratbez.BSplineCurve(3, [0, 0, 0, 0, 1, 2, 2, 2, 2], [[0, 0], [1, 2], [2, -1], [3, 2], [4, 0]], [1, 2, 1, 0.5, 1])
    c = b.to_composite()
    u = np.linspace(0, 2, 13)
    assert np.allclose(b.eval(u), c.eval(u), atol=1e-13)
    # C2 at the simple knot u = 1 (degree 3): the second derivatives agree from both pieces.
    left, right = c.segments
    assert np.allclose(left.derivative(1.0, 2), right.derivative(0.0, 2), rtol=1e-10)
    lo, hi = b.split(0.7)
    assert np.allclose(lo.eval(0.5), b.eval(0.5)) and np.allclose(hi.eval(1.5), b.eval(1.5))
    assert b.elevate().degree == 4
    assert np.allclose(b.elevate().eval(u), b.eval(u), atol=1e-12)


def test_patches_evaluate_exactly():
    # A bilinear patch is the plane z = 0 with normal +z; the sphere octant triangle has K = 1.
    t = ratbez.TensorPatch([[[0, 0, 0], [0, 1, 0]], [[1, 0, 0], [1, 1, 0]]])
    assert np.allclose(t.eval(0.25, 0.5), [0.25, 0.5, 0])
    assert np.allclose(t.normal(0.3, 0.3), [0, 0, 1])
    assert t.eval([0.1, 0.2], [0.3, 0.4]).shape == (2, 3)
    # A quadratic triangle on the plane x + y + z = 1 with its edge midpoints: linear precision, K = 0.
    c = np.eye(3)
    mid = lambda i, j: (c[i] + c[j]) / 2
    flat = ratbez.TrianglePatch(2, [c[0], mid(0, 1), mid(0, 2), c[1], mid(1, 2), c[2]])
    assert np.allclose(flat.eval(0.2, 0.3), [0.2, 0.3, 0.5], atol=1e-15)
    assert np.allclose(flat.normal(0.2, 0.3), np.ones(3) / math.sqrt(3)) or np.allclose(
        flat.normal(0.2, 0.3), -np.ones(3) / math.sqrt(3)
    )
    assert flat.curvature(0.2, 0.3)["gaussian"] == pytest.approx(0.0, abs=1e-12)


def test_bspline_surface_is_its_patches():
    rng = np.random.default_rng(1)
    pts = rng.random((4, 3, 3))
    s = ratbez.BSplineSurface((2, 1), [0, 0, 0, 1, 2, 2, 2], [0, 0, 1, 2, 2], pts, 0.5 + rng.random((4, 3)))
    rows, cols, patches = s.to_patches()
    assert (rows, cols) == (2, 2) and len(patches) == 4
    # The first patch covers [0, 1] × [0, 1] of the surface's domain.
    assert np.allclose(patches[0].eval(0.5, 0.5), s.eval(0.5, 0.5), atol=1e-13)
    assert s.weights.shape == (4, 3) and s.points.shape == (4, 3, 3)


def test_a_rounding_off_the_domain_is_its_end(quarter_circle, wave):
    """CAD files store an edge's range beside its curve's knots: a rounding beyond an end is that end."""
    assert np.array_equal(quarter_circle.eval(1 + 1e-15), quarter_circle.eval(1.0))
    assert np.array_equal(wave.eval([-1e-16, 2 + 4e-16]), wave.eval([0.0, 2.0]))
    with pytest.raises(ValueError, match="outside the domain"):
        quarter_circle.eval(1 + 1e-9)
    t = ratbez.TensorPatch([[[0, 0, 0], [0, 1, 0]], [[1, 0, 0], [1, 1, 0]]])
    assert np.array_equal(t.eval(1 + 1e-15, -1e-15), t.eval(1.0, 0.0))
    with pytest.raises(ValueError, match="outside the domain"):
        t.eval(0.5, 1.001)
