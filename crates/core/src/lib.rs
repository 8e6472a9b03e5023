//! soilpen-core: the simulation engine.
//!
//! Data flow of one run: [`scene`] (parse and validate a TOML scene) →
//! `Simulation::new` (assemble only what the scene needs) → per step:
//! neighbour update, contact detection, contact forces, gather, integrate,
//! monitors.
#![warn(missing_docs)]
// The one exception, the AVX-512 contact kernel, allows it for itself.
#![deny(unsafe_code)]

pub mod bed;
pub mod checkpoint;
pub mod contact;
pub mod crushing;
pub mod energy;
pub mod error;
pub mod guards;
pub mod integrate;
pub mod materials;
pub mod neighbors;
pub mod output;
pub mod particles;
pub mod projectile;
pub mod scene;
pub mod sim;
pub mod study;
pub mod timestep;
pub mod walls;

pub use energy::EnergyReport;
pub use error::{EngineError, StabilityError};
pub use sim::Simulation;
