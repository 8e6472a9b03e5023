//! Engine and scene errors as Python exceptions.
//!
//! `SceneError` (a `ValueError`) carries `file`, `line`, `column` and `key`
//! attributes; `StabilityError` (a `RuntimeError`) carries `quantity`,
//! `particle`, `step` and `time`.

use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use soilpen_core::scene::SceneError as CoreSceneError;
use soilpen_core::EngineError;

create_exception!(
    soilpen,
    SceneError,
    PyValueError,
    "A scene is invalid: the message names file, line, column and key."
);
create_exception!(
    soilpen,
    StabilityError,
    PyRuntimeError,
    "A run became numerically unstable and was stopped."
);

/// Converts a scene error, keeping where it is as attributes.
pub fn scene_error(py: Python<'_>, e: &CoreSceneError) -> PyErr {
    let err = SceneError::new_err(e.to_string());
    let value = err.value(py);
    let loc = e.location();
    let file = loc
        .and_then(|l| l.file.as_ref())
        .map(|p| p.display().to_string());
    let _ = value.setattr("file", file);
    let _ = value.setattr("line", loc.and_then(|l| l.line));
    let _ = value.setattr("column", loc.and_then(|l| l.column));
    let _ = value.setattr("key", e.key());
    err
}

/// Converts an engine error: scene problems and refused time steps become
/// `SceneError`, aborts `StabilityError`.
pub fn engine_error(py: Python<'_>, e: &EngineError) -> PyErr {
    match e {
        EngineError::Scene(s) => scene_error(py, s),
        EngineError::Stability(s) => {
            let err = StabilityError::new_err(e.to_string());
            let value = err.value(py);
            let _ = value.setattr("quantity", s.quantity.to_string());
            let _ = value.setattr("particle", s.particle);
            let _ = value.setattr("step", s.step);
            let _ = value.setattr("time", s.time);
            err
        }
        EngineError::TimeStepTooLarge { .. } => unplaced_scene_error(py, e, Some("simulation.dt")),
        EngineError::Assembly(_) => unplaced_scene_error(py, e, None),
    }
}

/// A `SceneError` with no place in a file: a refused time step (`key`
/// `simulation.dt`) or a scene the engine cannot assemble (no key: the
/// message names what).
fn unplaced_scene_error(py: Python<'_>, e: &EngineError, key: Option<&str>) -> PyErr {
    let err = SceneError::new_err(e.to_string());
    let value = err.value(py);
    let _ = value.setattr("file", py.None());
    let _ = value.setattr("line", py.None());
    let _ = value.setattr("column", py.None());
    let _ = value.setattr("key", key);
    err
}
