//! The native module `cdpr._cdpr` of the Python package `cdpr` (python/pkg/cdpr/ re-exports it).
//!
//! Thin wrappers: every call goes to the library functions the `cdpr` command calls, on the
//! same types ([`cdpr::Design`], [`cdpr::Robot`], [`cdpr::grid::evaluate`],
//! [`cdpr::GlobalIndices`], [`cdpr::link`], [`cdpr::explore`], [`cdpr::statics`], [`cdpr::motion`],
//! [`cdpr::synthesis`]); this crate
//! only converts between them and Python (numpy arrays for maps and matrices, dicts laid out
//! as the command's JSON for the rest) and releases the GIL while the core computes.
//!
//! - [`design`]: `Design` (the model: a dict, a path or the JSON text), `preset`, `presets`.
//! - [`evaluate`]: `Design.evaluate` and its `Evaluation` (the maps as 2-D float64 arrays).
//! - [`pose`]: `Design.pose` and its `Pose` (A, J, K, the indices, the forces).
//! - [`motion`]: `Design.motion` and its `Motion` (the samples of the trajectory as arrays).
//! - [`synth`]: `Design.synthesise` and its `Synthesis` (the design found, its certificate).
//! - [`explore`]: `explore`, `merge`, `candidates` (sharded enumerations of C).
//!
//! Errors of the core become `cdpr.DesignError` (python/pkg/cdpr/_support.py), with the message
//! the command prints and the field it names.

use pyo3::prelude::*;

mod convert;
mod design;
mod evaluate;
mod explore;
mod motion;
mod pose;
mod synth;

/// `cdpr.DesignError(message, field, cable, actuator)` for a core error: the message as the
/// command prints it (one line), the field (design-file path) and the cable and actuator it
/// names.
pub(crate) fn design_error(py: Python<'_>, e: &cdpr::Error) -> PyErr {
    raise(
        py,
        &cdpr::cli::one_line(&e.to_string()),
        e.field_name(),
        e.cable(),
        e.actuator(),
    )
}

/// `cdpr.DesignError` about argument `arg` of a Python call: "ARG: DETAIL".
pub(crate) fn arg_error(py: Python<'_>, arg: &str, detail: &str) -> PyErr {
    raise(
        py,
        &format!("{arg}: {}", cdpr::cli::one_line(detail)),
        Some(arg),
        None,
        None,
    )
}

/// A `cdpr.DesignError` with these attributes (the class lives in cdpr/_support.py so that
/// it pickles with its attributes, e.g. back from a Dask or Ray worker).
fn raise(
    py: Python<'_>,
    message: &str,
    field: Option<&str>,
    cable: Option<usize>,
    actuator: Option<usize>,
) -> PyErr {
    let made = py
        .import("cdpr._support")
        .and_then(|m| m.getattr("DesignError"))
        .and_then(|t| t.call1((message, field, cable, actuator)));
    match made {
        Ok(v) => PyErr::from_value(v),
        Err(e) => e,
    }
}

/// The native module.
#[pymodule]
fn _cdpr(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<design::Design>()?;
    m.add_class::<evaluate::Evaluation>()?;
    m.add_class::<pose::Pose>()?;
    m.add_class::<motion::Motion>()?;
    m.add_class::<synth::Synthesis>()?;
    m.add_function(wrap_pyfunction!(design::preset, m)?)?;
    m.add_function(wrap_pyfunction!(design::presets, m)?)?;
    m.add_function(wrap_pyfunction!(explore::explore, m)?)?;
    m.add_function(wrap_pyfunction!(explore::merge, m)?)?;
    m.add_function(wrap_pyfunction!(explore::candidates, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
