"""Fair a build123d spline by its weights and write it to STEP.

build123d interpolates the points with a cubic B-spline (all weights 1); ratbez keeps its knots and poles
and chooses the weights that minimise ∫ α‖X''‖² + β‖X'''‖² (stiffness-integral), then the faired curve goes
back into build123d as an Edge, is swept into a pipe, and both are written to one STEP file.

    pip install ./python build123d
    python3 python/examples/fair_a_build123d_spline.py [out.step]
"""

import sys

import build123d as bd
import numpy as np
from OCP.BRepBuilderAPI import BRepBuilderAPI_MakeEdge

import ratbez
from ratbez.occ import from_occ, to_occ

out = sys.argv[1] if len(sys.argv) > 1 else "faired-spline.step"

# A wavy guide curve, as a designer might click it in.
spline = bd.Edge.make_spline([(0, 0, 0), (10, 6, 2), (20, -4, 4), (30, 9, 2), (40, 0, 0), (50, 3, -2)])

curve = from_occ(spline)  # a ratbez BSplineCurve: the same knots, poles and weights as OpenCASCADE's
faired, report = ratbez.fair(curve, criterion="stiffness-integral")
print(report)
print("weights", np.round(report.weights, 4))

u = np.linspace(*curve.domain, 400)
for name, c in [("build123d", curve), ("faired", faired)]:
    k = c.curvature(u)
    print(f"{name:9}: curvature {k.min():.4f} … {k.max():.4f} 1/mm, stiffness {ratbez.energy(c, criterion='stiffness-integral'):.3f}")

print(f"the faired curve is within {np.abs(faired.eval(u) - curve.eval(u)).max():.2f} mm of build123d's (same poles)")

edge = bd.Edge(BRepBuilderAPI_MakeEdge(to_occ(faired)).Edge())
profile = bd.Plane(origin=edge.position_at(0), z_dir=edge.tangent_at(0)) * bd.Circle(1.0)
pipe = bd.sweep(profile.face(), path=bd.Wire([edge]))
bd.export_step(bd.Compound([edge, pipe]), out)
print(f"wrote {out}: the faired curve and a pipe along it")
