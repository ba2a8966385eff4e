"""Shared fixtures: curves whose answers are known from outside the code under test."""

import math

import numpy as np
import pytest

import ratbez


@pytest.fixture
def fig14():
    """The degree-4 example of Bonneau 1993, §3.2, Fig. 14 (unit weights)."""
    return ratbez.RationalBezier([[0, 0, 0], [0, 1, 1.2], [0, 2, 0.8], [0, 3, 1], [0, 4, 0]])


@pytest.fixture
def quarter_circle():
    """The unit quarter circle as a rational quadratic (weights 1, √2/2, 1): κ = 1, length π/2."""
    return ratbez.RationalBezier([[1, 0], [1, 1], [0, 1]], [1, math.sqrt(0.5), 1])


@pytest.fixture
def wave():
    """Two cubics end to end, G1 at the joint (u = 1), both turning clockwise: G2 is reachable by weights."""
    a = ratbez.RationalBezier([[0, 0], [1, 1], [2, 1.5], [3, 1.5]], [1, 2, 0.5, 1])
    b = ratbez.RationalBezier([[3, 1.5], [4, 1.5], [5, 1], [6, 0]], [1, 0.7, 1.5, 1], interval=(1, 2))
    return ratbez.CompositeCurve([a, b])


def quintics(n, seed=7):
    """n planar quintic arches with random interior weights (as the Rust batch bench generates)."""
    rng = np.random.default_rng(seed)
    out = []
    for k in range(n):
        x = np.linspace(0, 5, 6) + 6 * k
        y = np.array([0, 1.0, 1.6, 1.4, 0.8, 0]) * (1 + 0.3 * rng.random())
        w = np.concatenate([[1], 0.5 + rng.random(4), [1]])
        out.append(ratbez.RationalBezier(np.stack([x, y], axis=1), w))
    return out
