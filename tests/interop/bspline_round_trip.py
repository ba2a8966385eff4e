#!/usr/bin/env python3
"""A real file's B-spline curves through ratbez and back: the original and the faired export read by
OpenCASCADE (STEP, IGES) or ezdxf (DXF), curve by curve in file order.

usage: bspline_round_trip.py ORIGINAL FAIRED [SCALE]

SCALE is the millimetres per unit of the original (ratbez writes millimetres; `ratbez import` prints it).
Checked for every B-spline curve of the original: the faired file has a B-spline of the same degree, the
same knot vector and the same poles (only the weights may differ; ratbez writes every other curve as a
B-spline too, so the original's B-splines are matched by their first pole among the faired file's), and OpenCASCADE finds it C^(p−k) at
every interior knot of multiplicity k: the one-sided derivatives up to order p − k agree (relative 1e-9).
Prints one line of counts; exit 1 with the first disagreement."""
import sys

from expected import checks

fail, near = checks("bspline_round_trip", 1e-9)


def occt_curves(path):
    from OCP.BRep import BRep_Tool
    from OCP.GeomAdaptor import GeomAdaptor_Curve
    from OCP.GeomAbs import GeomAbs_BSplineCurve
    from OCP.IFSelect import IFSelect_RetDone
    from OCP.TopAbs import TopAbs_EDGE, TopAbs_FACE
    from OCP.TopExp import TopExp_Explorer
    from OCP.TopoDS import TopoDS

    step = path.lower().endswith((".step", ".stp"))
    if step:
        from OCP.STEPControl import STEPControl_Reader as R
    else:
        from OCP.IGESControl import IGESControl_Reader as R
    r = R()
    if not step:
        from OCP.Interface import Interface_Static

        Interface_Static.SetIVal_s("read.iges.bspline.continuity", 0)
    if r.ReadFile(path) != IFSelect_RetDone:
        fail(f"{path}: OpenCASCADE cannot read it")
    r.TransferRoots()
    shape = r.OneShape()
    on_faces = set()
    fx = TopExp_Explorer(shape, TopAbs_FACE)
    while fx.More():
        e2 = TopExp_Explorer(fx.Current(), TopAbs_EDGE)
        while e2.More():
            on_faces.add(e2.Current().__hash__())
            e2.Next()
        fx.Next()
    surfaces = []
    from OCP.GeomAdaptor import GeomAdaptor_Surface
    from OCP.GeomAbs import GeomAbs_BSplineSurface

    fx = TopExp_Explorer(shape, TopAbs_FACE)
    while fx.More():
        a = GeomAdaptor_Surface(BRep_Tool.Surface_s(TopoDS.Face(fx.Current())))
        if a.GetType() == GeomAbs_BSplineSurface:
            surfaces.append(a.BSpline())
        fx.Next()
    occt_curves.surfaces = surfaces
    out = []
    ex = TopExp_Explorer(shape, TopAbs_EDGE)
    while ex.More():
        if ex.Current().__hash__() not in on_faces:
            a = GeomAdaptor_Curve(BRep_Tool.Curve_s(TopoDS.Edge(ex.Current()), 0.0, 0.0))
            if a.GetType() == GeomAbs_BSplineCurve:
                out.append(a.BSpline())
        ex.Next()
    return out


def surface_form(s):
    """(degrees, flat knots u, flat knots v, poles row-major) of an OpenCASCADE B-spline surface."""
    flat = lambda n, k, m: [k(i) for i in range(1, n + 1) for _ in range(m(i))]
    ku = flat(s.NbUKnots(), s.UKnot, s.UMultiplicity)
    kv = flat(s.NbVKnots(), s.VKnot, s.VMultiplicity)
    poles = [[s.Pole(i, j).X(), s.Pole(i, j).Y(), s.Pole(i, j).Z()] for i in range(1, s.NbUPoles() + 1) for j in range(1, s.NbVPoles() + 1)]
    return (s.UDegree(), s.VDegree(), s.NbUPoles(), s.NbVPoles()), ku + [None] + kv, poles


def occt_form(bs):
    knots, mults = [bs.Knot(i) for i in range(1, bs.NbKnots() + 1)], [bs.Multiplicity(i) for i in range(1, bs.NbKnots() + 1)]
    poles = [[bs.Pole(i).X(), bs.Pole(i).Y(), bs.Pole(i).Z()] for i in range(1, bs.NbPoles() + 1)]
    return bs.Degree(), knots, mults, poles


def occt_continuity(bs, what):
    """C^(p−k) at every interior knot, by OpenCASCADE's one-sided derivatives (LocalDN on each side)."""
    p = bs.Degree()
    checked = 0
    for i in range(bs.FirstUKnotIndex() + 1, bs.LastUKnotIndex()):
        u, k = bs.Knot(i), bs.Multiplicity(i)
        for d in range(1, p - k + 1):
            left, right = bs.LocalDN(u, i - 1, i, d), bs.LocalDN(u, i, i + 1, d)
            lv, rv = [left.X(), left.Y(), left.Z()], [right.X(), right.Y(), right.Z()]
            near(lv, rv, max(abs(x) for x in lv + rv), f"{what}: derivative {d} at knot {u} (multiplicity {k})")
        checked += 1
    return checked


def dxf_curves(path):
    import ezdxf

    doc = ezdxf.readfile(path)
    out = []
    for e in doc.modelspace():
        if e.dxftype() == "SPLINE" and len(e.control_points):
            out.append((e.dxf.degree, list(e.knots), [list(q) for q in e.control_points]))
    return out


def match(original, faired, scale, what):
    """For each original (degree, knots, poles), the faired curve with the same degree, knots and poles
    (poles times `scale`); fails naming the first original curve without one."""
    used = set()
    pairs = []
    for i, (p, k, q) in enumerate(original):
        q = [[x * scale for x in v] for v in q]
        size = max(1.0, max(abs(x) for v in q for x in v))
        found = None
        for j, (pf, kf, qf) in enumerate(faired):
            if j in used or pf != p or len(kf) != len(k) or len(qf) != len(q):
                continue
            if all(max(abs(a - b) for a, b in zip(x, y)) <= 1e-9 * size for x, y in zip(q, qf)):
                found = j
                break
        if found is None:
            fail(f"{what}: original B-spline {i} (degree {p}, {len(k)} knots, {len(q)} poles) has no curve with "
                 f"the same degree, knot count and poles in the faired file")
        near(faired[found][1], k, max(1.0, max(abs(x) for x in k)), f"{what}: B-spline {i} knots")
        used.add(found)
        pairs.append((i, found))
    return pairs


def main():
    original, faired = sys.argv[1:3]
    scale = float(sys.argv[3]) if len(sys.argv) > 3 else 1.0
    if original.lower().endswith(".dxf"):
        a, b = dxf_curves(original), dxf_curves(faired)
        pairs = match(a, b, scale, faired)
        poles = sum(len(a[i][2]) for i, _ in pairs)
        print(f"bspline_round_trip: {faired}: {len(a)} splines, {poles} poles, the same knots and poles")
        return
    a = occt_curves(original)
    sa = occt_curves.surfaces
    b = occt_curves(faired)
    sb = occt_curves.surfaces
    fa, fb = [occt_form(c) for c in a], [occt_form(c) for c in b]
    flat = lambda f: (f[0], [k for k, m in zip(f[1], f[2]) for _ in range(m)], f[3])
    pairs = match([flat(f) for f in fa], [flat(f) for f in fb], scale, faired)
    knots = sum(occt_continuity(b[j], f"{faired}: curve {j}") for _, j in pairs)
    poles = sum(len(fa[i][3]) for i, _ in pairs)
    # Surfaces: the same degrees, knot vectors and net (matched by their first pole).
    ua = [surface_form(x) for x in sa]
    ub = [surface_form(x) for x in sb]
    nets = sum(len(u[2]) for u in ua)
    spairs = match([(u[0], [k for k in u[1] if k is not None], u[2]) for u in ua],
                   [(u[0], [k for k in u[1] if k is not None], u[2]) for u in ub], scale, faired)
    print(f"bspline_round_trip: {faired}: {len(a)} B-spline curves, {poles} poles, the same knots and poles; "
          f"C^(p-k) at all {knots} interior knots; {len(spairs)} B-spline surfaces, {nets} poles, the same knots and net")


main()
