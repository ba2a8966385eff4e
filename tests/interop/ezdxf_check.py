#!/usr/bin/env python3
"""Read a DXF file ratbez exported in ezdxf and compare it with the document it came from.

usage: ezdxf_check.py DOC.json EXPORTED.dxf EVAL.json

Checked: the drawing is R2000 or later and in millimetres; one SPLINE per curve, in order, whose degree,
control points, weights (up to one factor) and knots are the document's segments as one B-spline; its
point and first derivative at u = each segment's parameter agree with ratbez's evaluation
(`ratbez eval --at 0,0.25,0.5,0.75,1`). Exit 1 with the first disagreement."""
import json
import sys

import ezdxf

from expected import checks, expected_bspline, intervals

TOL = 1e-11


fail, near = checks("ezdxf_check", TOL)


def main():
    doc_path, path, eval_path = sys.argv[1:4]
    doc = json.load(open(doc_path))
    ev = json.load(open(eval_path))
    try:
        dxf = ezdxf.readfile(path)
    except Exception as e:  # noqa: BLE001 - any reader failure is the finding
        fail(f"{path}: ezdxf cannot read it: {e}")
    auditor = dxf.audit()
    if auditor.has_errors:
        fail(f"{path}: ezdxf's audit finds errors: {[str(e.message) for e in auditor.errors]}")
    if auditor.has_fixes:
        fail(f"{path}: ezdxf's audit repairs it: {[str(e.message) for e in auditor.fixes]}")
    if dxf.dxfversion < "AC1015":
        fail(f"{path}: version {dxf.dxfversion}, below R2000 (AC1015)")
    if dxf.header.get("$INSUNITS") != 4:
        fail(f"{path}: $INSUNITS is {dxf.header.get('$INSUNITS')}, not 4 (millimetres)")
    splines = [e for e in dxf.modelspace() if e.dxftype() == "SPLINE"]
    curves = doc.get("curves", [])
    if len(splines) != len(curves):
        fail(f"{path}: {len(splines)} splines for {len(curves)} curves")
    for ci, (sp, curve) in enumerate(zip(splines, curves)):
        what = f"{path}: curve {ci} {curve['name']!r}"
        p, poles, weights, knots = expected_bspline(curve)
        bs = sp.construction_tool()
        if sp.dxf.degree != p or len(sp.control_points) != len(poles):
            fail(f"{what}: degree {sp.dxf.degree} with {len(sp.control_points)} poles, expected {p} with {len(poles)}")
        size = max(abs(x) for q in poles for x in q)
        for i, q in enumerate(poles):
            near(sp.control_points[i], q, size, f"{what} pole {i}")
        w = list(sp.weights) if len(sp.weights) else [1.0] * len(poles)
        near([x / w[0] for x in w], [x / weights[0] for x in weights], 1, f"{what} weights")
        near(list(sp.knots), knots, max(abs(k) for k in knots), f"{what} knots")
        for si, (iv, sev) in enumerate(zip(intervals(curve), ev["curves"][ci]["segments"])):
            for smp in sev["samples"]:
                t = smp["t"]
                # Inside the span, where both sides of a C0 knot are not in question.
                if 0 < t < 1:
                    u = iv[0] + t * (iv[1] - iv[0])
                    pt, d1 = bs.derivative(u, n=1)
                    near(pt, smp["point"], size, f"{what} segment {si} point at u = {u}")
                    near(d1, smp["d1"], size / (iv[1] - iv[0]), f"{what} segment {si} X' at u = {u}")
                else:
                    u = iv[0] + t * (iv[1] - iv[0])
                    near(bs.point(u), smp["point"], size, f"{what} segment {si} point at u = {u}")
    print(f"ezdxf_check: {path}: {len(splines)} splines agree")


main()
