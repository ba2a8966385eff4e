//! The `ratbez` Python package's native module (`ratbez._ratbez`): a thin, typed layer over the Rust
//! library — every number is computed by `ratbez-core`, `ratbez-opt` and `ratbez-exchange`.

use pyo3::prelude::*;

mod convert;
mod curve;
mod document;
mod element;
mod fair;
mod json;
mod patch;
mod settings;

pyo3::create_exception!(
    ratbez,
    FairingError,
    pyo3::exceptions::PyRuntimeError,
    "A solve failed (the solver's reason in the message); bad input raises ValueError instead."
);

#[pymodule]
fn _ratbez(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("FairingError", m.py().get_type::<FairingError>())?;
    m.add("DEFAULT_WEIGHT_BOUNDS", ratbez_core::document::DEFAULT_WEIGHT_BOUNDS)?;
    m.add_class::<curve::PyRationalBezier>()?;
    m.add_class::<curve::PyCompositeCurve>()?;
    m.add_class::<curve::PyBSplineCurve>()?;
    m.add_class::<patch::PyTensorPatch>()?;
    m.add_class::<patch::PyTrianglePatch>()?;
    m.add_class::<patch::PyBSplineSurface>()?;
    m.add_class::<fair::PyFairReport>()?;
    m.add_class::<document::PyDocument>()?;
    m.add_function(wrap_pyfunction!(fair::fair, m)?)?;
    m.add_function(wrap_pyfunction!(fair::fair_many, m)?)?;
    m.add_function(wrap_pyfunction!(fair::energy, m)?)?;
    m.add_function(wrap_pyfunction!(document::analyse, m)?)?;
    m.add_function(wrap_pyfunction!(document::import_cad, m)?)?;
    m.add_function(wrap_pyfunction!(document::export_cad, m)?)?;
    Ok(())
}
