"""The README's example and python/examples run as a user runs them (each where its optional packages are
installed: matplotlib, build123d)."""

import os
import re
import subprocess
import sys

import numpy as np
import pytest

import ratbez

HERE = os.path.dirname(os.path.abspath(__file__))
PACKAGE = os.path.dirname(HERE)


def test_the_readme_example_draws_its_combs(tmp_path, monkeypatch):
    matplotlib = pytest.importorskip("matplotlib")
    matplotlib.use("Agg")
    with open(os.path.join(PACKAGE, "README.md"), encoding="utf-8") as f:
        code = re.search(r"```python\n(.*?)```", f.read(), re.S).group(1)
    assert len(code.strip().splitlines()) <= 13
    monkeypatch.chdir(tmp_path)
    exec(compile(code, "README.md", "exec"), {})
    assert (tmp_path / "comb.png").stat().st_size > 10_000


def test_the_build123d_example_writes_the_faired_spline(tmp_path):
    bd = pytest.importorskip("build123d")
    from ratbez.occ import from_occ

    out = tmp_path / "faired.step"
    script = os.path.join(PACKAGE, "examples", "fair_a_build123d_spline.py")
    run = subprocess.run([sys.executable, script, str(out)], capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stderr
    # What the STEP file holds, read back by ratbez's own reader, is the spline with the faired weights.
    spline = bd.Edge.make_spline([(0, 0, 0), (10, 6, 2), (20, -4, 4), (30, 9, 2), (40, 0, 0), (50, 3, -2)])
    expected, report = ratbez.fair(from_occ(spline), criterion="stiffness-integral")
    doc, imported = ratbez.import_cad(out)
    assert imported["bsplines"] == 1
    (curve,) = doc.curves
    assert np.allclose(curve.weights, expected.weights, rtol=1e-12)
    assert np.allclose(curve.points, expected.points, atol=1e-9)
    assert report.local_minimum


def test_import_is_quick():
    """`import ratbez` loads the extension and nothing else (numpy is imported by the caller)."""
    code = "import numpy, time; t = time.perf_counter(); import ratbez; print(time.perf_counter() - t)"
    took = min(float(subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout) for _ in range(3))
    assert took < 0.2, f"import ratbez took {took:.3f} s"
