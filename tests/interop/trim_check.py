#!/usr/bin/env python3
"""Trimmed faces through ratbez: OpenCASCADE reads ratbez's export (STEP or IGES) of a faired trimmed model and every face's
area (BRepGProp to 1e-8) is the one ratbez's `analyse` gives over its trim, to 0.5 %, face for face.

Usage: trim_check.py EXPORTED.{step,igs} ANALYSE.json"""
import json
import sys

from OCP.BRepGProp import BRepGProp
from OCP.GProp import GProp_GProps
from OCP.IFSelect import IFSelect_RetDone
from OCP.IGESControl import IGESControl_Reader
from OCP.STEPControl import STEPControl_Reader
from OCP.TopAbs import TopAbs_FACE
from OCP.TopExp import TopExp_Explorer
from OCP.TopoDS import TopoDS


def main():
    exported, analysis = sys.argv[1], json.load(open(sys.argv[2]))
    r = IGESControl_Reader() if exported.endswith(".igs") else STEPControl_Reader()
    if r.ReadFile(exported) != IFSelect_RetDone:
        sys.exit(f"trim_check: OpenCASCADE cannot read {exported}")
    r.TransferRoots()
    areas = []
    ex = TopExp_Explorer(r.OneShape(), TopAbs_FACE)
    while ex.More():
        g = GProp_GProps()
        BRepGProp.SurfaceProperties_s(TopoDS.Face(ex.Current()), g, 1e-8)
        areas.append(g.Mass())
        ex.Next()
    ours = [s["area"] for s in analysis["surfaces"]]
    if len(areas) != len(ours):
        sys.exit(f"trim_check: {exported}: OpenCASCADE reads {len(areas)} faces, ratbez wrote {len(ours)}")
    worst = 0.0
    for i, (a, b) in enumerate(zip(areas, ours)):
        rel = abs(a - b) / max(abs(a), 1e-300)
        worst = max(worst, rel)
        if rel > 5e-3:
            sys.exit(f"trim_check: {exported}: face {i}: OpenCASCADE's area {a}, ratbez's {b}")
    print(f"trim_check: {exported}: {len(areas)} trimmed faces, areas within {worst:.1e} of OpenCASCADE's")


if __name__ == "__main__":
    main()
