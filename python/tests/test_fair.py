"""Fairing through Python: the thesis' numbers, batches, energies and documents."""

import math

import numpy as np
import pytest

import ratbez
from conftest import quintics

# Bonneau 1993, §3.2, Fig. 14: stiffness at the ends, α = 0.8, β = 0.2, from unit weights.
FIG14_WEIGHTS = [1, 0.72756, 0.65027, 0.71681, 1]


def test_fig14_through_python(fig14):
    faired, report = ratbez.fair(fig14)
    assert report.before == pytest.approx(695.808, abs=1e-3)
    assert report.after == pytest.approx(53.2738, abs=1e-4)
    assert np.allclose(report.weights, FIG14_WEIGHTS, atol=1e-5)
    assert np.allclose(faired.weights, report.weights) and np.array_equal(faired.points, fig14.points)
    assert report.converged and report.local_minimum and report.outcome == "verified_minimum"
    assert report.iterations > 0 and "FairReport(outcome='verified_minimum'" in repr(report)
    assert ratbez.energy(faired) == pytest.approx(report.after, rel=1e-12)
    assert report.to_dict()["outcome"] == "verified_minimum"


def test_the_minimum_is_a_minimum(fig14):
    """No random perturbation of the faired interior weights lowers the criterion (brute force)."""
    faired, report = ratbez.fair(fig14, weight_bounds="none")
    rng = np.random.default_rng(3)
    w = np.asarray(report.weights)
    for _ in range(50):
        trial = w.copy()
        trial[1:-1] *= np.exp(0.05 * rng.standard_normal(3))
        assert ratbez.energy(fig14.with_weights(trial)) >= report.after * (1 - 1e-12)


def test_criteria_and_settings(fig14, wave):
    _, integral = ratbez.fair(fig14, criterion="stiffness-integral")
    assert integral.local_minimum and integral.after < integral.before
    _, two = ratbez.fair(fig14, criterion="stiffness", at=(0.25, 0.75))
    assert two.local_minimum
    _, bounded = ratbez.fair(fig14, weight_bounds=(0.9, 1.1))
    assert bounded.outcome == "bounded_minimum" and bounded.active_bounds
    assert all(0.9 - 1e-12 <= w <= 1.1 + 1e-12 for w in bounded.weights)
    _, held = ratbez.fair(fig14, fixed=[2])
    _, budget = ratbez.fair(fig14, criterion="bending-integral", max_iters=1)
    assert not budget.local_minimum and np.allclose(budget.weights, fig14.weights)  # nothing written
    faired, g2 = ratbez.fair(wave, criterion="stiffness", g2=True)
    assert len(g2.segments) == 2 and len(g2.joints) == 1 and g2.joints[0]["reachable"]
    k = g2.joints[0]["curvature_after"]
    assert k[0] == pytest.approx(k[1], rel=1e-8)
    left, right = faired.segments
    assert left.curvature(1.0) == pytest.approx(right.curvature(0.0), rel=1e-8)  # evaluated, not reported


def test_a_composite_report_says_what_its_worst_segment_did(wave):
    _, r = ratbez.fair(wave, criterion="bending-integral", max_iters=1)
    assert not r.converged and not r.local_minimum and r.outcome == "iteration_budget"
    assert all(s.outcome == "iteration_budget" for s in r.segments)
    assert np.allclose(r.weights[0], wave.segments[0].weights)  # nothing written
    _, bounded = ratbez.fair(wave, criterion="stiffness-integral", weight_bounds=(0.99, 1.01))
    assert bounded.active_bounds == [] and any(s.active_bounds for s in bounded.segments)


def test_composite_report_sums_its_segments(wave):
    _, r = ratbez.fair(wave, criterion="stiffness-integral")
    assert r.before == pytest.approx(sum(s.before for s in r.segments))
    assert r.after == pytest.approx(sum(s.after for s in r.segments))
    assert len(r.weights) == 2 and r.weights[1].shape == (4,)
    values = ratbez.energy(wave, criterion="stiffness-integral")
    assert values.shape == (2,) and values.sum() == pytest.approx(r.before)


def test_bspline_stays_c2():
    b = ratbez.BSplineCurve(3, [0, 0, 0, 0, 1, 2, 3, 3, 3, 3], [[0, 0], [1, 2], [2, -1], [3, 2], [4, 0], [5, 1]], [1, 2, 1, 0.5, 1, 1])
    faired, r = ratbez.fair(b, criterion="stiffness-integral")
    assert r.local_minimum and r.after < r.before
    assert np.array_equal(faired.knots, b.knots) and np.array_equal(faired.points, b.points)
    c = faired.to_composite().segments
    for left, right in zip(c, c[1:]):
        assert np.allclose(left.derivative(1.0, 2) / left.interval[1] ** 0, right.derivative(0.0, 2), rtol=1e-8, atol=1e-8)


def test_patches_fair():
    rng = np.random.default_rng(5)
    x, y = np.meshgrid(np.linspace(0, 3, 4), np.linspace(0, 3, 4), indexing="ij")
    pts = np.stack([x, y, 0.3 * np.sin(x + y)], axis=2)
    patch = ratbez.TensorPatch(pts, 0.5 + rng.random((4, 4)))
    faired, r = ratbez.fair(patch)
    assert r.local_minimum and r.after <= r.before and r.weights.shape == (4, 4)
    assert faired.weights.shape == (4, 4)
    _, twist = ratbez.fair(patch, criterion="twist")
    assert twist.outcome in ("closed_form", "no_closed_form")


def test_fair_many_equals_fair_one_by_one():
    segs = quintics(200)
    batch = ratbez.fair_many(segs)
    assert len(batch) == len(segs)
    for s, (faired, report) in zip(segs, batch):
        one, r = ratbez.fair(s)
        assert np.array_equal(faired.weights, one.weights)
        assert (report.before, report.after, report.iterations) == (r.before, r.after, r.iterations)


def test_analyse(wave):
    a = ratbez.analyse(wave)
    assert a["planar"] and len(a["segments"]) == 2 and len(a["joints"]) == 1
    assert a["joints"][0]["g1"] and a["joints"][0]["knot"] == 1.0
    # The S-shaped first cubic (0,0),(1,1),(2,1),(3,0) has no inflection; the wave changes sign at the joint.
    s = ratbez.RationalBezier([[0, 0], [1, 1], [2, -1], [3, 0]])
    (f,) = ratbez.analyse(s)["inflections"]
    assert f["t"] == pytest.approx(0.5)  # by symmetry


def test_documents_round_trip(tmp_path, fig14, wave):
    doc = ratbez.Document([fig14, wave], [ratbez.TensorPatch(np.random.default_rng(0).random((3, 3, 3)))])
    path = tmp_path / "d.json"
    doc.save(path)
    back = ratbez.Document.load(path)
    assert back.curve_names == ["curve 1", "curve 2"] and len(back.surfaces) == 1
    assert np.allclose(back.curves[1].eval(1.5), wave.eval(1.5))
    faired, report = back.fair()
    assert report["curves"][0]["segments"][0].after == pytest.approx(53.2738, abs=1e-4)
    skipped = ratbez.export_cad(faired, tmp_path / "d.dxf")
    assert any("surface" in s for s in skipped)  # DXF holds no surfaces, and says so
    ratbez.export_cad(faired, tmp_path / "d.step")
    again, rep = ratbez.import_cad(tmp_path / "d.step")
    assert rep["format"] == "STEP" and rep["curves"] == 2 and rep["skipped"] == []
    c = again.curves[0]
    assert np.allclose(c.eval(0.5 * sum(c.domain)), faired.curves[0].eval(0.5), atol=1e-9)


def test_a_closed_dxf_spline_stays_closed_and_smooth(tmp_path):
    """ezdxf writes a closed periodic spline (wrapped poles, unclamped knots); ratbez reads it as ezdxf
    evaluates it, and fairing its weights keeps it closed and C2 at the seam (the wrapped weights tied)."""
    ezdxf = pytest.importorskip("ezdxf")
    from ezdxf.math import closed_uniform_bspline

    loop = closed_uniform_bspline([(0, 0, 0), (4, 0, 0), (6, 3, 0), (3, 6, 0), (-1, 4, 0)], order=4)
    doc = ezdxf.new("R2000")
    doc.header["$INSUNITS"] = 4  # millimetres
    spline = doc.modelspace().add_spline()
    spline.apply_construction_tool(loop)
    spline.closed = True
    doc.saveas(tmp_path / "loop.dxf")
    read, report = ratbez.import_cad(tmp_path / "loop.dxf")
    assert report["bsplines"] == 1 and report["scale"] == 1.0
    (curve,) = read.curves
    lo, hi = curve.domain
    # On the knot domain [u_p, u_(n+1)] ezdxf's evaluation is the B-spline's, at the same parameters.
    for u, p in zip(np.linspace(lo, hi, 9), loop.points(np.linspace(lo, hi, 9))):
        assert np.allclose(curve.eval(u), [p.x, p.y, p.z], atol=1e-12)
    faired, r = ratbez.fair(curve, criterion="stiffness-integral")
    assert r.local_minimum and r.after < r.before and "periodic" in r.normalisation
    for order in range(3):
        assert np.allclose(faired.derivative(lo, order), faired.derivative(hi, order), atol=1e-9)


def test_dxf_layers_come_back(tmp_path):
    """A drawing's layers, read by ezdxf after ratbez wrote it back: the same layers, not one per curve."""
    ezdxf = pytest.importorskip("ezdxf")
    doc = ezdxf.new("R2000")
    doc.header["$INSUNITS"] = 4
    for k in range(3):
        doc.modelspace().add_line((k, 0), (k, 1), dxfattribs={"layer": "WALLS"})
    doc.modelspace().add_circle((9, 0), 1, dxfattribs={"layer": "HOLES"})
    doc.saveas(tmp_path / "plan.dxf")
    read, _ = ratbez.import_cad(tmp_path / "plan.dxf")
    assert read.curve_layers == ["WALLS"] * 3 + ["HOLES"]
    ratbez.export_cad(read, tmp_path / "back.dxf")
    back = ezdxf.readfile(tmp_path / "back.dxf")
    assert sorted({e.dxf.layer for e in back.modelspace()}) == ["HOLES", "WALLS"]
    audit = back.audit()
    assert not audit.has_errors and not audit.has_fixes
