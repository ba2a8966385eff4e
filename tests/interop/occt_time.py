#!/usr/bin/env python3
"""Time OpenCASCADE's STEPControl_Reader (read + transfer) on the file the exchange bench writes.

usage: occt_time.py [target/bench-10000-curves.step]
Prints the best of three runs of ReadFile and of TransferRoots, in seconds, for comparison with
`cargo bench -p ratbez-exchange --bench exchange` (ratbez's import of the same file)."""
import sys
import time

from OCP.IFSelect import IFSelect_RetDone
from OCP.STEPControl import STEPControl_Reader
from OCP.TopAbs import TopAbs_EDGE
from OCP.TopExp import TopExp_Explorer

path = sys.argv[1] if len(sys.argv) > 1 else "target/bench-10000-curves.step"
best_read, best_total = float("inf"), float("inf")
for _ in range(3):
    t0 = time.perf_counter()
    r = STEPControl_Reader()
    assert r.ReadFile(path) == IFSelect_RetDone
    t1 = time.perf_counter()
    r.TransferRoots()
    shape = r.OneShape()
    t2 = time.perf_counter()
    best_read, best_total = min(best_read, t1 - t0), min(best_total, t2 - t0)
edges = 0
ex = TopExp_Explorer(shape, TopAbs_EDGE)
while ex.More():
    edges += 1
    ex.Next()
print(f"OpenCASCADE STEPControl_Reader on {path}: ReadFile {best_read:.3f} s, ReadFile + TransferRoots {best_total:.3f} s ({edges} edges)")
