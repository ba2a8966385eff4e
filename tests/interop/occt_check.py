#!/usr/bin/env python3
"""Read a file ratbez exported in OpenCASCADE and compare it with the document it came from.

usage: occt_check.py DOC.json EXPORTED.{step,igs} EVAL.json

EVAL.json is `ratbez eval DOC --at 0,0.25,0.5,0.75,1 --at-uv ... --at-bary ...` (UV and BARY below).
Checked: for every curve the B-spline OCCT reads has the poles, weights (up to one factor) and knots that
the document's segments give (elevated to the highest degree, shared weights rescaled, interior knots of
multiplicity p), and its point and first derivative at u = the segment's parameter agree with ratbez's
evaluation; for every surface, OCCT's surface at the patch parameters agrees with ratbez's points.
Exit 1 with the first disagreement."""
import json
import sys

from expected import checks, expected_bspline, intervals

from OCP.BRep import BRep_Tool
from OCP.GeomAdaptor import GeomAdaptor_Curve
from OCP.gp import gp_Pnt, gp_Vec
from OCP.IFSelect import IFSelect_RetDone
from OCP.TopAbs import TopAbs_EDGE, TopAbs_FACE
from OCP.TopExp import TopExp_Explorer
from OCP.TopoDS import TopoDS

TS = [0, 0.25, 0.5, 0.75, 1]
UV = [(0, 0), (0.25, 0.5), (0.7, 0.9), (1, 1), (0.5, 0.1)]
TOL = 1e-11


fail, near = checks("occt_check", TOL)


def read(path):
    if path.lower().endswith((".step", ".stp")):
        from OCP.STEPControl import STEPControl_Reader as R
    else:
        from OCP.IGESControl import IGESControl_Reader as R
    r = R()
    if not path.lower().endswith((".step", ".stp")):
        # After the reader exists (it initialises the statics): keep C0 B-splines whole.
        from OCP.Interface import Interface_Static
        Interface_Static.SetIVal_s("read.iges.bspline.continuity", 0)
    if r.ReadFile(path) != IFSelect_RetDone:
        fail(f"{path}: OpenCASCADE cannot read it")
    r.TransferRoots()
    return r.OneShape()


def occ_knots(c):
    out = []
    for i in range(1, c.NbKnots() + 1):
        out += [c.Knot(i)] * c.Multiplicity(i)
    return out


def spans(degree, n, knots):
    return [(knots[k], knots[k + 1]) for k in range(degree, n) if knots[k + 1] > knots[k]]


def check_bspline_face(path, face, s, pev, si, near):
    """A `bspline` surface is one face whose surface is the B-spline itself: at patch (r, c)'s (s, t) it is
    at u in u-span c and v in v-span r."""
    b = s["bspline"]
    us = spans(b["degree"][0], len(b["points"]), b["knots_u"])
    vs = spans(b["degree"][1], len(b["points"][0]), b["knots_v"])
    surf = BRep_Tool.Surface_s(face)
    size = max(abs(x) for row in b["points"] for q in row for x in q)
    for k, patch in enumerate(pev):
        r, c = divmod(k, len(us))
        for smp in patch["samples"]:
            uu, vv = smp["uv"] if "uv" in smp else (smp["u"], smp["v"])
            u = us[c][0] + uu * (us[c][1] - us[c][0])
            v = vs[r][0] + vv * (vs[r][1] - vs[r][0])
            g = surf.Value(u, v)
            near([g.X(), g.Y(), g.Z()], smp["point"], size, f"{path}: surface {si} {s['name']!r} patch {k} at ({u}, {v})")
    return 1


def main():
    doc_path, path, eval_path = sys.argv[1:4]
    doc = json.load(open(doc_path))
    ev = json.load(open(eval_path))
    shape = read(path)
    edges = []
    ex = TopExp_Explorer(shape, TopAbs_EDGE)
    faces_edges = set()
    fx = TopExp_Explorer(shape, TopAbs_FACE)
    faces = []
    while fx.More():
        faces.append(TopoDS.Face(fx.Current()))
        e2 = TopExp_Explorer(fx.Current(), TopAbs_EDGE)
        while e2.More():
            faces_edges.add(e2.Current().__hash__())
            e2.Next()
        fx.Next()
    while ex.More():
        if ex.Current().__hash__() not in faces_edges:
            edges.append(TopoDS.Edge(ex.Current()))
        ex.Next()
    curves = doc.get("curves", [])
    if len(edges) != len(curves):
        fail(f"{path}: OpenCASCADE reads {len(edges)} loose edges, the document has {len(curves)} curves")
    for ci, (edge, curve) in enumerate(zip(edges, curves)):
        geom = BRep_Tool.Curve_s(edge, 0.0, 0.0)
        bs = GeomAdaptor_Curve(geom).BSpline()
        p, poles, weights, knots = expected_bspline(curve)
        what = f"{path}: curve {ci} {curve['name']!r}"
        size = max(abs(x) for q in poles for x in q)
        if bs.Degree() != p or bs.NbPoles() != len(poles):
            fail(f"{what}: degree {bs.Degree()} with {bs.NbPoles()} poles, expected {p} with {len(poles)}")
        for i, (q, w) in enumerate(zip(poles, weights)):
            g = bs.Pole(i + 1)
            near([g.X(), g.Y(), g.Z()], q, size, f"{what} pole {i}")
            near([bs.Weight(i + 1) / bs.Weight(1)], [w / weights[0]], 1, f"{what} weight {i}")
        near(occ_knots(bs), knots, max(abs(k) for k in knots), f"{what} knots")
        k0 = bs.FirstUKnotIndex()
        for si, (iv, sev) in enumerate(zip(intervals(curve), ev["curves"][ci]["segments"])):
            for smp in sev["samples"]:
                u = iv[0] + smp["t"] * (iv[1] - iv[0])
                pnt, d1 = gp_Pnt(), gp_Vec()
                # On the segment's own span: at a C0 knot the two sides' derivatives differ.
                bs.LocalD1(u, k0 + si, k0 + si + 1, pnt, d1)
                near([pnt.X(), pnt.Y(), pnt.Z()], smp["point"], size, f"{what} segment {si} point at u = {u}")
                near([d1.X(), d1.Y(), d1.Z()], smp["d1"], size / (iv[1] - iv[0]), f"{what} segment {si} X' at u = {u}")
    surfaces = doc.get("surfaces", [])
    fi = 0
    for si, s in enumerate(surfaces):
        if "bspline" in s:
            fi = check_bspline_face(path, faces[fi], s, ev["surfaces"][si]["patches"], si, near) + fi
            continue
        grid = s.get("grid")
        n = len(s["patches"])
        pev = ev["surfaces"][si]["patches"]
        # A grid whose shared weights agree is one B-spline face; otherwise one face per patch.
        merged = bool(grid) and n > 1 and len(faces) - fi < n
        for k, patch in enumerate(s["patches"]):
            face = faces[fi] if merged else faces[fi + k]
            surf = BRep_Tool.Surface_s(face)
            rows, cols = grid if grid else (1, 1)
            r, c = (k // cols, k % cols) if merged else (0, 0)
            what = f"{path}: surface {si} {s['name']!r} patch {k}"
            pts = patch["points"]
            size = max(abs(x) for q in (pts if patch["type"] == "triangle" else [y for row in pts for y in row]) for x in q)
            for smp in pev[k]["samples"]:
                if patch["type"] == "triangle":
                    a, b, _ = smp["bary"]
                    uu, vv = a, (b / (1 - a) if a < 1 else 0.0)
                else:
                    uu, vv = smp["uv"] if "uv" in smp else (smp["u"], smp["v"])
                g = surf.Value(c + uu, r + vv)
                near([g.X(), g.Y(), g.Z()], smp["point"], size, f"{what} at ({uu}, {vv})")
        fi += 1 if merged else n
    if fi != len(faces):
        fail(f"{path}: OpenCASCADE reads {len(faces)} faces, the document gives {fi}")
    print(f"occt_check: {path}: {len(edges)} curves, {len(faces)} faces agree")


main()
