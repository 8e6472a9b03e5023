//! Engine errors: what stopped a run or refused a scene, in words a user can act on.
//!
//! One enum, [`EngineError`], for everything [`crate::Simulation`] can refuse
//! or abort with; a stability abort carries a [`StabilityError`] naming the
//! quantity, the particle (in input order), the step and the time.

use crate::scene::SceneError;
use std::fmt;

/// A stability guard's abort: the run stopped with the last good state kept.
#[derive(Debug, Clone, PartialEq)]
pub struct StabilityError {
    /// The monitored quantity (`"overlap/radius"`, `"non-finite state"`, ...).
    pub quantity: String,
    /// The particle concerned, by its index in input order, if one is.
    pub particle: Option<usize>,
    /// Step count at which the guard fired.
    pub step: u64,
    /// Simulated time at which the guard fired \[s\].
    pub time: f64,
    /// The measured value.
    pub value: f64,
    /// The abort level it exceeded.
    pub limit: f64,
    /// A full sentence for the user, including what to change.
    pub message: String,
}

impl fmt::Display for StabilityError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for StabilityError {}

/// Everything the engine can refuse or abort with.
#[derive(Debug, thiserror::Error)]
pub enum EngineError {
    /// The scene is invalid (also raised for particle files that cannot be read).
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// A user time step above the stable limit.
    #[error("dt = {given:e} s is above the stable limit {limit:e} s ({reason}); use a smaller dt or dt = \"auto\"")]
    TimeStepTooLarge {
        /// The time step the scene asked for \[s\].
        given: f64,
        /// The stable limit \[s\].
        limit: f64,
        /// What sets the limit (Rayleigh or Hertz contact time, which materials).
        reason: String,
    },
    /// A stability guard aborted the run.
    #[error("{0}")]
    Stability(StabilityError),
    /// The scene asks for something the engine cannot assemble.
    #[error("cannot assemble the simulation: {0}")]
    Assembly(String),
}

impl From<StabilityError> for EngineError {
    fn from(e: StabilityError) -> Self {
        EngineError::Stability(e)
    }
}

impl EngineError {
    /// A scene error placed in the scene file `path` (see
    /// [`SceneError::in_file`]; the file is read for the key's line, best
    /// effort); other errors unchanged. For callers that assemble a scene
    /// loaded from a file: `Simulation::new` only sees the scene.
    pub fn in_scene_file(self, path: &std::path::Path) -> Self {
        match self {
            EngineError::Scene(e) => {
                let text = std::fs::read_to_string(path).ok();
                EngineError::Scene(e.in_file(path, text.as_deref()))
            }
            other => other,
        }
    }
}
