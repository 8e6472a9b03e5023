//! soilpen-core: the simulation engine.
//!
//! Data flow of one run: [`scene`] (parse and validate a TOML scene) →
//! `Simulation::new` (assemble only what the scene needs) → per step:
//! opening kick and drift ([`integrate`]), neighbour update
//! ([`neighbors`]), contact forces and gather ([`contact::kernel`]),
//! closing kick, monitors ([`guards`], [`energy`]). Inside a run of steps
//! the closing kick and the next opening go with the contact pass, block by
//! block ([`contact::sweep`]).
#![warn(missing_docs)]
// The exceptions allow it for themselves: the AVX-512 contact kernel and
// opening (`contact::kernel_avx512`, `integrate::open_wide`), and the fused
// pass's shared access (`contact::sweep`, `contact::column`), and the
// prefetch hint (`contact::prefetch`).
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
