"""OpenCASCADE (OCP) objects in and out: fair a spline of a build123d, cadquery or OCP script in place.

    from ratbez.occ import from_occ, to_occ
    curve = from_occ(edge)                  # TopoDS_Edge, Geom_BSplineCurve, Geom_BezierCurve, ...
    faired, report = ratbez.fair(curve, criterion="stiffness-integral")
    geom = to_occ(faired)                   # a Geom_BSplineCurve with the same knots and poles

`from_occ` reads `Geom_BezierCurve`, `Geom_BSplineCurve`, `Geom_BezierSurface`, `Geom_BSplineSurface`,
`TopoDS_Edge` and `TopoDS_Face` (any other edge or face geometry — lines, circles, cylinders, extrusions —
through OpenCASCADE's exact NURBS conversion). An edge gives the part of its curve between its vertices,
in the edge's placement (across a periodic curve's seam too); a face gives its whole underlying surface
(its trimming loops are not carried). Periodic B-splines are read in their non-periodic form (the same
curve). A degenerated edge (the pole of a sphere: a point) raises ValueError. `to_occ` gives
`Geom_BezierCurve` for a RationalBezier, `Geom_BSplineCurve` for a BSplineCurve or CompositeCurve,
`Geom_BezierSurface` for a TensorPatch and `Geom_BSplineSurface` for a BSplineSurface.

Needs OCP (`pip install cadquery-ocp-novtk`, which build123d also installs); importing this module without
it raises ImportError with that advice.
"""

from __future__ import annotations

from typing import Any, Iterable, List, Sequence, Tuple, Union

try:
    from OCP.BRep import BRep_Tool
    from OCP.BRepAdaptor import BRepAdaptor_Curve, BRepAdaptor_Surface
    from OCP.BRepBuilderAPI import BRepBuilderAPI_NurbsConvert
    from OCP.Geom import (
        Geom_BezierCurve,
        Geom_BezierSurface,
        Geom_BSplineCurve,
        Geom_BSplineSurface,
    )
    from OCP.Geom import Geom_TrimmedCurve
    from OCP.GeomConvert import GeomConvert
    from OCP.GeomAbs import (
        GeomAbs_BezierCurve,
        GeomAbs_BezierSurface,
        GeomAbs_BSplineCurve,
        GeomAbs_BSplineSurface,
    )
    from OCP.gp import gp_Pnt

    try:  # OCCT 8 (cadquery-ocp-novtk 8, build123d): the NCollection arrays by their element type
        from OCP.OCP.collections import Array1_double as TColStd_Array1OfReal
        from OCP.OCP.collections import Array1_gp_Pnt as TColgp_Array1OfPnt
        from OCP.OCP.collections import Array1_int as TColStd_Array1OfInteger
        from OCP.OCP.collections import Array2_double as TColStd_Array2OfReal
        from OCP.OCP.collections import Array2_gp_Pnt as TColgp_Array2OfPnt
    except ImportError:  # OCCT 7 (cadquery-ocp 7, cadquery)
        from OCP.TColgp import TColgp_Array1OfPnt, TColgp_Array2OfPnt
        from OCP.TColStd import TColStd_Array1OfInteger, TColStd_Array1OfReal, TColStd_Array2OfReal
    from OCP.TopAbs import TopAbs_EDGE, TopAbs_FACE
    from OCP.TopoDS import TopoDS, TopoDS_Edge, TopoDS_Face, TopoDS_Shape
except ImportError as e:  # pragma: no cover - exercised only without OCP
    raise ImportError(
        "ratbez.occ needs OpenCASCADE's Python bindings: pip install cadquery-ocp-novtk "
        "(build123d and cadquery install them too)"
    ) from e

import numpy as np

from . import BSplineCurve, BSplineSurface, CompositeCurve, RationalBezier, TensorPatch, TrianglePatch

Curve = Union[RationalBezier, BSplineCurve, CompositeCurve]
Surface = Union[TensorPatch, BSplineSurface]

# A relative gap below which an edge's range is the whole of its curve's domain.
_SAME = 1e-12


def _xyz(p: Any) -> List[float]:
    return [p.X(), p.Y(), p.Z()]


def _flat_knots(n: int, knot: Any, mult: Any) -> List[float]:
    return [knot(i) for i in range(1, n + 1) for _ in range(mult(i))]


def _bezier_curve(c: Any) -> RationalBezier:
    n = c.NbPoles()
    points = [_xyz(c.Pole(i)) for i in range(1, n + 1)]
    return RationalBezier(points, [c.Weight(i) for i in range(1, n + 1)])


def _bspline_curve(c: Any) -> BSplineCurve:
    if c.IsPeriodic():
        c = c.Copy()  # OCP gives the copy its own type, Geom_BSplineCurve
        c.SetNotPeriodic()
    n = c.NbPoles()
    knots = _flat_knots(c.NbKnots(), c.Knot, c.Multiplicity)
    points = [_xyz(c.Pole(i)) for i in range(1, n + 1)]
    return BSplineCurve(c.Degree(), knots, points, [c.Weight(i) for i in range(1, n + 1)])


def _bezier_surface(s: Any) -> TensorPatch:
    nu, nv = s.NbUPoles(), s.NbVPoles()
    points = [[_xyz(s.Pole(i, j)) for j in range(1, nv + 1)] for i in range(1, nu + 1)]
    weights = [[s.Weight(i, j) for j in range(1, nv + 1)] for i in range(1, nu + 1)]
    return TensorPatch(points, weights)


def _bspline_surface(s: Any) -> BSplineSurface:
    if s.IsUPeriodic() or s.IsVPeriodic():
        s = s.Copy()
        if s.IsUPeriodic():
            s.SetUNotPeriodic()
        if s.IsVPeriodic():
            s.SetVNotPeriodic()
    nu, nv = s.NbUPoles(), s.NbVPoles()
    ku = _flat_knots(s.NbUKnots(), s.UKnot, s.UMultiplicity)
    kv = _flat_knots(s.NbVKnots(), s.VKnot, s.VMultiplicity)
    points = [[_xyz(s.Pole(i, j)) for j in range(1, nv + 1)] for i in range(1, nu + 1)]
    weights = [[s.Weight(i, j) for j in range(1, nv + 1)] for i in range(1, nu + 1)]
    return BSplineSurface((s.UDegree(), s.VDegree()), ku, kv, points, weights)


def _trimmed(curve: BSplineCurve, first: float, last: float) -> BSplineCurve:
    """The part of `curve` on [first, last] (an edge's range), exactly, by knot insertion."""
    lo, hi = curve.domain
    tol = _SAME * max(1.0, abs(lo), abs(hi))
    if first > lo + tol:
        curve = curve.split(first)[1]
    if last < hi - tol:
        curve = curve.split(last)[0]
    return curve


def _edge(edge: Any) -> Curve:
    if BRep_Tool.Degenerated_s(edge):
        raise ValueError("a degenerated edge (the pole or apex of its face's surface) is a point, not a curve")
    a = BRepAdaptor_Curve(edge)
    if a.GetType() not in (GeomAbs_BSplineCurve, GeomAbs_BezierCurve):
        converted = BRepBuilderAPI_NurbsConvert(edge, True).Shape()
        a = BRepAdaptor_Curve(TopoDS.Edge(converted))
    first, last = a.FirstParameter(), a.LastParameter()
    if a.GetType() == GeomAbs_BezierCurve:
        seg = _bezier_curve(a.Bezier())
        if first <= _SAME and last >= 1.0 - _SAME:
            return seg
        return _trimmed(CompositeCurve([seg]).to_bspline(), first, last)
    bs = a.BSpline()
    lo, hi = bs.FirstParameter(), bs.LastParameter()
    tol = _SAME * max(1.0, abs(lo), abs(hi))
    if first < lo - tol or last > hi + tol:
        # A periodic curve's edge across its seam: OpenCASCADE's exact conversion of the trimmed curve.
        bs = GeomConvert.CurveToBSplineCurve_s(Geom_TrimmedCurve(bs, first, last))
    return _trimmed(_bspline_curve(bs), first, last)


def _face(face: Any) -> Surface:
    a = BRepAdaptor_Surface(face, False)
    if a.GetType() not in (GeomAbs_BSplineSurface, GeomAbs_BezierSurface):
        converted = BRepBuilderAPI_NurbsConvert(face, True).Shape()
        a = BRepAdaptor_Surface(TopoDS.Face(converted), False)
    if a.GetType() == GeomAbs_BezierSurface:
        return _bezier_surface(a.Bezier())
    return _bspline_surface(a.BSpline())


def _wrapped(obj: Any) -> Any:
    """The OCP object inside a build123d or cadquery wrapper (their `.wrapped`)."""
    return getattr(obj, "wrapped", obj)


def from_occ(obj: Any) -> Union[Curve, Surface]:
    """The ratbez curve or surface of an OpenCASCADE object (see the module's documentation).

    Accepts Geom_BezierCurve, Geom_BSplineCurve, Geom_BezierSurface, Geom_BSplineSurface, TopoDS_Edge,
    TopoDS_Face (or a shape that is one), and build123d/cadquery Edge and Face objects (their `.wrapped`).
    Raises TypeError for anything else.
    """
    obj = _wrapped(obj)
    if isinstance(obj, Geom_BSplineCurve):
        return _bspline_curve(obj)
    if isinstance(obj, Geom_BezierCurve):
        return _bezier_curve(obj)
    if isinstance(obj, Geom_BSplineSurface):
        return _bspline_surface(obj)
    if isinstance(obj, Geom_BezierSurface):
        return _bezier_surface(obj)
    if isinstance(obj, TopoDS_Edge):
        return _edge(obj)
    if isinstance(obj, TopoDS_Face):
        return _face(obj)
    if isinstance(obj, TopoDS_Shape) and obj.ShapeType() == TopAbs_EDGE:
        return _edge(TopoDS.Edge(obj))
    if isinstance(obj, TopoDS_Shape) and obj.ShapeType() == TopAbs_FACE:
        return _face(TopoDS.Face(obj))
    raise TypeError(
        "from_occ takes a Geom_BezierCurve, Geom_BSplineCurve, Geom_BezierSurface, Geom_BSplineSurface, "
        f"TopoDS_Edge or TopoDS_Face, got {type(obj).__name__}"
    )


def _pnt(p: Sequence[float]) -> gp_Pnt:
    return gp_Pnt(float(p[0]), float(p[1]), float(p[2]) if len(p) > 2 else 0.0)


def _reals(values: Iterable[float]) -> TColStd_Array1OfReal:
    values = [float(v) for v in values]
    a = TColStd_Array1OfReal(1, len(values))
    for i, v in enumerate(values):
        a.SetValue(i + 1, float(v))
    return a


def _distinct(flat: Iterable[float]) -> Tuple[TColStd_Array1OfReal, TColStd_Array1OfInteger]:
    knots: List[float] = []
    mults: List[int] = []
    for k in flat:
        if knots and k == knots[-1]:
            mults[-1] += 1
        else:
            knots.append(float(k))
            mults.append(1)
    m = TColStd_Array1OfInteger(1, len(mults))
    for i, v in enumerate(mults):
        m.SetValue(i + 1, v)
    return _reals(knots), m


def _poles(points: np.ndarray) -> TColgp_Array1OfPnt:
    a = TColgp_Array1OfPnt(1, len(points))
    for i, p in enumerate(points):
        a.SetValue(i + 1, _pnt(p))
    return a


def _net(points: np.ndarray, weights: np.ndarray) -> Tuple[TColgp_Array2OfPnt, TColStd_Array2OfReal]:
    nu, nv = weights.shape
    poles = TColgp_Array2OfPnt(1, nu, 1, nv)
    w = TColStd_Array2OfReal(1, nu, 1, nv)
    for i in range(nu):
        for j in range(nv):
            poles.SetValue(i + 1, j + 1, _pnt(points[i, j]))
            w.SetValue(i + 1, j + 1, float(weights[i, j]))
    return poles, w


def to_occ(element: Union[Curve, Surface]) -> Any:
    """The OpenCASCADE geometry of a ratbez curve or surface, with its weights (see the module's
    documentation). A 2-D element is placed in the plane z = 0. Raises TypeError for a TrianglePatch
    (OpenCASCADE has no triangular Bézier patch) and anything that is not a ratbez element."""
    if isinstance(element, RationalBezier):
        return Geom_BezierCurve(_poles(element.points), _reals(element.weights))
    if isinstance(element, CompositeCurve):
        return to_occ(element.to_bspline())
    if isinstance(element, BSplineCurve):
        knots, mults = _distinct(element.knots)
        return Geom_BSplineCurve(_poles(element.points), _reals(element.weights), knots, mults, element.degree, False)
    if isinstance(element, TensorPatch):
        poles, w = _net(element.points, element.weights)
        return Geom_BezierSurface(poles, w)
    if isinstance(element, BSplineSurface):
        poles, w = _net(element.points, element.weights)
        (ku, mu), (kv, mv) = _distinct(element.knots[0]), _distinct(element.knots[1])
        p, q = element.degree
        return Geom_BSplineSurface(poles, w, ku, kv, mu, mv, p, q, False, False)
    if isinstance(element, TrianglePatch):
        raise TypeError("OpenCASCADE has no triangular Bézier patch; a TrianglePatch cannot be converted")
    raise TypeError(f"to_occ takes a ratbez curve or surface, got {type(element).__name__}")
