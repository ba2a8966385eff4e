"""ratbez: variational design of rational Bézier curves and surfaces (Bonneau 1993).

The designer places the control points; ratbez chooses the weights that make the shape fairest. This
package is a thin, typed layer over the Rust library: every number is computed there.

    >>> import ratbez
    >>> seg = ratbez.RationalBezier([[0, 0, 0], [0, 1, 1.2], [0, 2, 0.8], [0, 3, 1], [0, 4, 0]])
    >>> faired, report = ratbez.fair(seg)
    >>> round(report.before, 3), round(report.after, 4)
    (695.808, 53.2738)

Curves: RationalBezier, CompositeCurve, BSplineCurve. Surfaces: TensorPatch, TrianglePatch,
BSplineSurface. Fairing: fair, fair_many, energy; analyse. Files: Document, import_cad, export_cad.
OpenCASCADE (OCP) objects: ratbez.occ.from_occ / to_occ.
"""

from ._ratbez import (
    DEFAULT_WEIGHT_BOUNDS,
    BSplineCurve,
    BSplineSurface,
    CompositeCurve,
    Document,
    FairingError,
    FairReport,
    RationalBezier,
    TensorPatch,
    TrianglePatch,
    __version__,
    analyse,
    energy,
    export_cad,
    fair,
    fair_many,
    import_cad,
)

__all__ = [
    "DEFAULT_WEIGHT_BOUNDS",
    "BSplineCurve",
    "BSplineSurface",
    "CompositeCurve",
    "Document",
    "FairingError",
    "FairReport",
    "RationalBezier",
    "TensorPatch",
    "TrianglePatch",
    "__version__",
    "analyse",
    "energy",
    "export_cad",
    "fair",
    "fair_many",
    "import_cad",
]
