"""Type stubs of ratbez. Shapes: n+1 control points of d = 2 or 3 coordinates; arrays are float64."""

from os import PathLike
from typing import Any, Dict, List, Literal, Optional, Sequence, Tuple, Union, overload

import numpy as np
import numpy.typing as npt

__version__: str
DEFAULT_WEIGHT_BOUNDS: Tuple[float, float]

ArrayLike = npt.ArrayLike
Array = npt.NDArray[np.float64]
Param = Union[float, npt.ArrayLike]
Path = Union[str, PathLike[str]]

class FairingError(RuntimeError):
    """A solve failed; bad input raises ValueError instead."""

class _Curve:
    @property
    def dim(self) -> int:
        """2 or 3: the coordinates of the control points."""
    @property
    def domain(self) -> Tuple[float, float]:
        """The parameter domain of eval."""
    @overload
    def eval(self, t: float) -> Array: ...
    @overload
    def eval(self, t: npt.ArrayLike) -> Array: ...
    def derivative(self, t: Param, order: int = 1) -> Array:
        """The derivative of this order with respect to the parameter: shape (d,) or (m, d)."""
    def curvature(self, t: Param) -> Union[float, Array]:
        """κ = ‖X'×X''‖/‖X'‖³ (1/length units)."""
    def torsion(self, t: Param) -> Union[float, Array]:
        """τ = det(X', X'', X''')/‖X'×X''‖² (NaN where κ = 0)."""
    def frame(self, t: Param) -> Dict[str, Union[float, Array]]:
        """point, tangent, normal, binormal, curvature, torsion, speed."""
    def comb(self, samples: int = 64, scale: float = 1.0) -> Tuple[Array, Array]:
        """(points, tips) for a curvature comb: teeth from X to X + scale·κ·N on every Bézier piece."""
    def arclength(self, tol: float = 1e-10) -> float:
        """The length, to relative accuracy tol."""

class RationalBezier(_Curve):
    """One rational Bézier segment; eval(t) on its own parameter t in [0, 1]."""
    def __init__(
        self, points: ArrayLike, weights: Optional[ArrayLike] = None, interval: Tuple[float, float] = (0.0, 1.0)
    ) -> None: ...
    @property
    def points(self) -> Array:
        """Shape (n+1, d)."""
    @property
    def weights(self) -> Array:
        """Shape (n+1,)."""
    @property
    def degree(self) -> int: ...
    @property
    def interval(self) -> Tuple[float, float]: ...
    def with_weights(self, weights: ArrayLike) -> RationalBezier: ...
    def split(self, t: float) -> Tuple[RationalBezier, RationalBezier]: ...
    def elevate(self) -> RationalBezier: ...

class CompositeCurve(_Curve):
    """Segments end to end; eval(u) on the global parameter over their intervals."""
    def __init__(self, segments: Sequence[RationalBezier], closed: bool = False) -> None: ...
    @property
    def segments(self) -> List[RationalBezier]: ...
    @property
    def closed(self) -> bool: ...
    @property
    def knots(self) -> Array: ...
    @property
    def weights(self) -> List[Array]: ...
    def to_bspline(self) -> BSplineCurve: ...
    def __len__(self) -> int: ...

class BSplineCurve(_Curve):
    """A rational B-spline: len(points) + degree + 1 knots; eval(u) on [knots[p], knots[n+1]]."""
    def __init__(
        self, degree: int, knots: ArrayLike, points: ArrayLike, weights: Optional[ArrayLike] = None
    ) -> None: ...
    @property
    def degree(self) -> int: ...
    @property
    def knots(self) -> Array: ...
    @property
    def points(self) -> Array: ...
    @property
    def weights(self) -> Array: ...
    def with_weights(self, weights: ArrayLike) -> BSplineCurve: ...
    def split(self, u: float) -> Tuple[BSplineCurve, BSplineCurve]: ...
    def elevate(self) -> BSplineCurve: ...
    def to_composite(self) -> CompositeCurve: ...

class _Surface:
    @property
    def dim(self) -> int: ...
    def eval(self, u: Param, v: Param) -> Array:
        """The point: shape (d,) for numbers, (m, d) for arrays."""
    def normal(self, u: Param, v: Param) -> Array:
        """The unit normal Xu×Xv/‖Xu×Xv‖: shape (3,) or (m, 3)."""
    def curvature(self, u: Param, v: Param) -> Dict[str, Union[float, Array]]:
        """gaussian, mean, k1 ≥ k2."""

class TensorPatch(_Surface):
    """A tensor-product patch: points (m+1, n+1, d), weights (m+1, n+1); (u, v) in [0, 1]²."""
    def __init__(self, points: ArrayLike, weights: Optional[ArrayLike] = None) -> None: ...
    @property
    def points(self) -> Array: ...
    @property
    def weights(self) -> Array: ...
    @property
    def degree(self) -> Tuple[int, int]: ...
    def with_weights(self, weights: ArrayLike) -> TensorPatch: ...

class TrianglePatch(_Surface):
    """A triangular patch of degree n, (n+1)(n+2)/2 points; eval(u, v) at barycentric (u, v, 1 − u − v)."""
    def __init__(self, degree: int, points: ArrayLike, weights: Optional[ArrayLike] = None) -> None: ...
    @property
    def points(self) -> Array: ...
    @property
    def weights(self) -> Array: ...
    @property
    def degree(self) -> int: ...
    def with_weights(self, weights: ArrayLike) -> TrianglePatch: ...

class BSplineSurface(_Surface):
    """A rational B-spline surface: degree (p, q), a net (nu, nv, d), nu + p + 1 and nv + q + 1 knots."""
    def __init__(
        self,
        degree: Tuple[int, int],
        knots_u: ArrayLike,
        knots_v: ArrayLike,
        points: ArrayLike,
        weights: Optional[ArrayLike] = None,
    ) -> None: ...
    @property
    def degree(self) -> Tuple[int, int]: ...
    @property
    def knots(self) -> Tuple[Array, Array]: ...
    @property
    def points(self) -> Array: ...
    @property
    def weights(self) -> Array: ...
    @property
    def domain(self) -> Tuple[Tuple[float, float], Tuple[float, float]]: ...
    def with_weights(self, weights: ArrayLike) -> BSplineSurface: ...
    def to_patches(self) -> Tuple[int, int, List[TensorPatch]]: ...

Curve = Union[RationalBezier, CompositeCurve, BSplineCurve]
Surface = Union[TensorPatch, TrianglePatch, BSplineSurface]
Element = Union[Curve, Surface]
Outcome = Literal[
    "verified_minimum",
    "bounded_minimum",
    "closed_form",
    "nothing_to_fair",
    "saddle",
    "iteration_budget",
    "degenerate_drift",
    "stalled",
    "no_closed_form",
]

class FairReport:
    """What a fairing did. For a CompositeCurve: sums over `segments`, and `joints` for G2."""
    @property
    def before(self) -> float: ...
    @property
    def after(self) -> float: ...
    @property
    def iterations(self) -> int: ...
    @property
    def converged(self) -> bool: ...
    @property
    def local_minimum(self) -> bool: ...
    @property
    def outcome(self) -> Outcome: ...
    @property
    def termination(self) -> str: ...
    @property
    def weights(self) -> Union[Array, List[Array]]: ...
    @property
    def gradient_norm(self) -> float: ...
    @property
    def active_bounds(self) -> List[Dict[str, Any]]: ...
    @property
    def normalisation(self) -> Optional[str]: ...
    @property
    def segments(self) -> List[FairReport]: ...
    @property
    def joints(self) -> List[Dict[str, Any]]: ...
    def to_dict(self) -> Dict[str, Any]: ...

WeightBounds = Union[None, Literal["none", False], Tuple[float, float]]

def fair(
    curve: Element,
    criterion: Optional[str] = None,
    alpha: float = 0.8,
    beta: float = 0.2,
    at: Optional[Any] = None,
    g2: bool = False,
    weight_bounds: WeightBounds = None,
    max_iters: Optional[int] = None,
    fixed: Optional[Sequence[Any]] = None,
) -> Tuple[Any, FairReport]:
    """Choose the weights that minimise the criterion; the control points stay. (faired, report)."""

def fair_many(
    curves: Sequence[Element],
    criterion: Optional[str] = None,
    alpha: float = 0.8,
    beta: float = 0.2,
    at: Optional[Any] = None,
    g2: bool = False,
    weight_bounds: WeightBounds = None,
    max_iters: Optional[int] = None,
    fixed: Optional[Sequence[Any]] = None,
) -> List[Tuple[Any, FairReport]]:
    """fair on every element, in parallel in Rust with the GIL released."""

def energy(
    curve: Element,
    criterion: Optional[str] = None,
    alpha: float = 0.8,
    beta: float = 0.2,
    at: Optional[Any] = None,
    fixed: Optional[Sequence[Any]] = None,
) -> Union[float, Array]:
    """The criterion with the current weights (per segment for a CompositeCurve)."""

def analyse(curve: Curve) -> Dict[str, Any]:
    """Inflections, curvature extrema and each joint's continuity."""

class Document:
    """A ratbez document: named curves and surfaces with their fairing settings."""
    def __init__(self, curves: Sequence[Curve] = ..., surfaces: Sequence[Union[Surface, Sequence[Surface]]] = ...) -> None: ...
    @staticmethod
    def load(path: Path) -> Document: ...
    @staticmethod
    def from_json(text: str) -> Document: ...
    def to_json(self) -> str: ...
    def save(self, path: Path) -> None: ...
    @property
    def curves(self) -> List[Union[CompositeCurve, BSplineCurve]]: ...
    @property
    def surfaces(self) -> List[Union[BSplineSurface, List[Union[TensorPatch, TrianglePatch]]]]: ...
    @property
    def curve_names(self) -> List[str]: ...
    @property
    def surface_names(self) -> List[str]: ...
    @property
    def curve_layers(self) -> List[Optional[str]]: ...
    @property
    def surface_layers(self) -> List[Optional[str]]: ...
    def fair(self) -> Tuple[Document, Dict[str, Any]]: ...

def import_cad(path: Path, split: bool = False) -> Tuple[Document, Dict[str, Any]]:
    """Read STEP, IGES, DXF or SVG (by extension) into a document, in millimetres."""

def export_cad(doc: Document, path: Path, tolerance: Optional[float] = None) -> List[str]:
    """Write STEP, IGES, DXF, SVG or .json (by extension); returns what was not written, with reasons."""
