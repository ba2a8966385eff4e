"""The OpenCASCADE bridge: what OCP builds or reads, ratbez evaluates to the same points, and back.

Skipped where OCP (cadquery-ocp-novtk) is not installed; CI installs it."""

import math
import os

import numpy as np
import pytest

import ratbez

OCP = pytest.importorskip("OCP")

from OCP.BRepAdaptor import BRepAdaptor_Curve, BRepAdaptor_Surface  # noqa: E402
from OCP.BRepBuilderAPI import BRepBuilderAPI_MakeEdge  # noqa: E402
from OCP.BRepPrimAPI import BRepPrimAPI_MakeSphere  # noqa: E402
from OCP.GeomConvert import GeomConvert  # noqa: E402
from OCP.Geom import Geom_BSplineCurve, Geom_BSplineSurface, Geom_Circle  # noqa: E402
from OCP.gp import gp_Ax2, gp_Circ, gp_Dir, gp_Pnt  # noqa: E402
from OCP.OCP.collections import Array1_double, Array1_gp_Pnt, Array1_int, Array2_double, Array2_gp_Pnt  # noqa: E402
from OCP.STEPControl import STEPControl_Reader  # noqa: E402
from OCP.TopAbs import TopAbs_EDGE, TopAbs_FACE  # noqa: E402
from OCP.TopExp import TopExp_Explorer  # noqa: E402
from OCP.TopoDS import TopoDS  # noqa: E402

from ratbez.occ import from_occ, to_occ  # noqa: E402

FIXTURES = os.path.join(os.path.dirname(__file__), "..", "..", "tests", "fixtures")


def arr1(cls, values):
    a = cls(1, len(values))
    for i, v in enumerate(values):
        a.SetValue(i + 1, v)
    return a


def xyz(p):
    return [p.X(), p.Y(), p.Z()]


def occ_curve():
    """A rational cubic with a double knot, built by OpenCASCADE (not by ratbez)."""
    pts = [(0, 0, 0), (1, 2, 0.5), (3, 2.5, 1), (4, 1, 1.5), (6, 0, 2), (7, 1.5, 1), (8, 3, 0)]
    return Geom_BSplineCurve(
        arr1(Array1_gp_Pnt, [gp_Pnt(*p) for p in pts]),
        arr1(Array1_double, [1, 2, 0.5, 1.5, 1, 0.75, 1.25]),
        arr1(Array1_double, [0, 0.4, 0.7, 1]),
        arr1(Array1_int, [4, 1, 2, 4]),
        3,
    )


def test_a_bspline_from_occ_evaluates_as_occ_does():
    g = occ_curve()
    c = from_occ(g)
    assert c.degree == 3 and list(c.knots) == [0, 0, 0, 0, 0.4, 0.7, 0.7, 1, 1, 1, 1]
    assert np.allclose(c.weights, [1, 2, 0.5, 1.5, 1, 0.75, 1.25])
    for u in np.linspace(0, 1, 23):
        assert np.allclose(c.eval(u), xyz(g.Value(u)), atol=1e-12)
        d1 = g.DN(u, 1)
        assert np.allclose(c.derivative(u), [d1.X(), d1.Y(), d1.Z()], rtol=1e-10, atol=1e-9)


def test_faired_weights_go_back_to_occ():
    c = from_occ(occ_curve())
    faired, report = ratbez.fair(c, criterion="stiffness-integral")
    assert report.local_minimum and report.after < report.before
    g = to_occ(faired)
    assert g.NbPoles() == 7 and g.Degree() == 3
    assert [g.Knot(i) for i in range(1, g.NbKnots() + 1)] == [0, 0.4, 0.7, 1]
    assert [g.Multiplicity(i) for i in range(1, g.NbKnots() + 1)] == [4, 1, 2, 4]
    for i in range(7):
        assert g.Weight(i + 1) == pytest.approx(faired.weights[i], rel=1e-15)
        assert np.allclose(xyz(g.Pole(i + 1)), c.points[i], atol=0)  # the points stay
    for u in np.linspace(0, 1, 17):
        assert np.allclose(xyz(g.Value(u)), faired.eval(u), atol=1e-12)


def test_segments_and_patches_round_trip():
    seg = ratbez.RationalBezier([[0, 0], [1, 2], [3, 2], [4, 0]], [1, 2, 0.5, 1])
    g = to_occ(seg)
    assert np.allclose(xyz(g.Value(0.3)), list(seg.eval(0.3)) + [0.0], atol=1e-14)
    back = from_occ(g)
    assert np.allclose(back.weights, seg.weights) and np.allclose(back.points[:, :2], seg.points)
    rng = np.random.default_rng(2)
    patch = ratbez.TensorPatch(rng.random((3, 4, 3)), 0.5 + rng.random((3, 4)))
    s = to_occ(patch)
    assert np.allclose(xyz(s.Value(0.2, 0.7)), patch.eval(0.2, 0.7), atol=1e-14)
    assert np.allclose(from_occ(s).weights, patch.weights)
    wave = ratbez.CompositeCurve([seg, ratbez.RationalBezier([[4, 0], [5, -2], [6, 0]], interval=(1, 2))])
    b = to_occ(wave)
    assert np.allclose(xyz(b.Value(1.5)), list(wave.eval(1.5)) + [0.0], atol=1e-13)
    with pytest.raises(TypeError, match="triangular"):
        to_occ(ratbez.TrianglePatch(1, [[0, 0, 0], [1, 0, 0], [0, 1, 0]]))
    with pytest.raises(TypeError, match="from_occ takes"):
        from_occ(42)


def test_a_bspline_surface_from_occ():
    nu, nv = 3, 5
    sp, sw = Array2_gp_Pnt(1, nu, 1, nv), Array2_double(1, nu, 1, nv)
    for i in range(nu):
        for j in range(nv):
            sp.SetValue(i + 1, j + 1, gp_Pnt(i, j, 0.3 * i * j - 0.1 * j * j))
            sw.SetValue(i + 1, j + 1, 1.0 + 0.25 * ((i + j) % 3))
    g = Geom_BSplineSurface(
        sp, sw, arr1(Array1_double, [0, 1]), arr1(Array1_double, [0, 1.5, 2]), arr1(Array1_int, [3, 3]),
        arr1(Array1_int, [4, 1, 4]), 2, 3,
    )
    s = from_occ(g)
    assert s.degree == (2, 3) and s.points.shape == (3, 5, 3)
    for u, v in [(0.1, 0.2), (0.5, 1.5), (0.9, 1.99)]:
        assert np.allclose(s.eval(u, v), xyz(g.Value(u, v)), atol=1e-12)
    faired, report = ratbez.fair(s)
    assert report.local_minimum and report.after <= report.before
    back = to_occ(faired)
    assert back.Weight(2, 3) == pytest.approx(faired.weights[1, 2], rel=1e-15)
    assert np.allclose(xyz(back.Value(0.5, 1.5)), faired.eval(0.5, 1.5), atol=1e-12)


def test_an_edge_gives_its_trimmed_part():
    circle = Geom_Circle(gp_Circ(gp_Ax2(gp_Pnt(1, 2, 3), gp_Dir(0, 0, 1)), 2.0))
    edge = BRepBuilderAPI_MakeEdge(circle, 0.3, 2.0).Edge()
    c = from_occ(edge)
    u = np.linspace(*c.domain, 9)
    assert np.allclose(c.curvature(u), 0.5, atol=1e-12)  # a circle of radius 2
    assert np.allclose(np.linalg.norm(c.eval(u) - [1, 2, 3], axis=1), 2.0, atol=1e-12)
    assert np.allclose(c.eval(c.domain[0]), xyz(circle.Value(0.3)), atol=1e-12)
    assert np.allclose(c.eval(c.domain[1]), xyz(circle.Value(2.0)), atol=1e-12)
    assert c.arclength() == pytest.approx(2.0 * 1.7, rel=1e-10)


def test_an_edge_across_a_periodic_seam():
    """A periodic B-spline (OpenCASCADE's circle, period 2π) trimmed to [5, 7]: across the seam at 2π."""
    circle = GeomConvert.CurveToBSplineCurve_s(Geom_Circle(gp_Circ(gp_Ax2(gp_Pnt(0, 0, 0), gp_Dir(0, 0, 1)), 1.5)))
    assert circle.IsPeriodic()
    edge = BRepBuilderAPI_MakeEdge(circle, 5.0, 7.0).Edge()
    c = from_occ(edge)
    assert c.domain == pytest.approx((5.0, 7.0))
    a = BRepAdaptor_Curve(edge)
    for u in np.linspace(5.0, 7.0, 9):
        assert np.allclose(c.eval(u), xyz(a.Value(u)), atol=1e-12)
    assert np.allclose(c.curvature(np.linspace(5, 7, 5)), 1 / 1.5, rtol=1e-10)


def test_a_degenerated_edge_is_refused_with_the_reason():
    sphere = BRepPrimAPI_MakeSphere(1.0).Shape()
    ex = TopExp_Explorer(sphere, TopAbs_EDGE)
    refused = 0
    while ex.More():
        edge = TopoDS.Edge(ex.Current())
        try:
            c = from_occ(edge)
            assert np.allclose(np.linalg.norm(c.eval(np.linspace(*c.domain, 5)), axis=1), 1.0, atol=1e-9)
        except ValueError as e:
            assert "degenerated edge" in str(e)
            refused += 1
        ex.Next()
    assert refused >= 1  # the poles


def test_every_edge_and_face_of_a_step_file():
    """occt-shapes.step, read by OpenCASCADE: each B-spline edge and face, from_occ, at OCP's own points."""
    reader = STEPControl_Reader()
    reader.ReadFile(os.path.join(FIXTURES, "occt-shapes.step"))
    reader.TransferRoots()
    shape = reader.OneShape()
    checked = 0
    ex = TopExp_Explorer(shape, TopAbs_EDGE)
    while ex.More():
        edge = TopoDS.Edge(ex.Current())
        a = BRepAdaptor_Curve(edge)
        c = from_occ(edge)
        lo, hi = a.FirstParameter(), a.LastParameter()
        ends = [xyz(a.Value(lo)), xyz(a.Value(hi))]
        assert np.allclose([c.eval(c.domain[0]), c.eval(c.domain[1])], ends, atol=1e-9)
        if a.GetType().name.endswith("BSplineCurve"):
            for u in np.linspace(lo, hi, 7):
                assert np.allclose(c.eval(u), xyz(a.Value(u)), atol=1e-9)
        checked += 1
        ex.Next()
    fx = TopExp_Explorer(shape, TopAbs_FACE)
    while fx.More():
        face = TopoDS.Face(fx.Current())
        a = BRepAdaptor_Surface(face, False)
        s = from_occ(face)
        if a.GetType().name.endswith("BSplineSurface"):
            for u, v in [(0.3, 0.6), (0.1, 0.9)]:
                uu = a.FirstUParameter() + u * (a.LastUParameter() - a.FirstUParameter())
                vv = a.FirstVParameter() + v * (a.LastVParameter() - a.FirstVParameter())
                assert np.allclose(s.eval(uu, vv), xyz(a.Value(uu, vv)), atol=1e-9)
            checked += 1
        fx.Next()
    assert checked >= 3
