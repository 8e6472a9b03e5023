//! Empirical penetration formulas for projectiles in soil.
//!
//! Pure functions, SI at every public boundary (kg, m, m/s, Pa), no engine
//! dependency. Each model has
//!
//! * a checked function returning an [`Estimate`] (depth plus the violated
//!   application [`Limits`]): [`young()`], [`kar()`], [`petry()`],
//!   [`schardin()`], [`poncelet()`], [`cavity_expansion()`];
//! * an unchecked inline `*_depth` function, the hot path;
//! * a vectorised `*_into` function over slices (used by the Python binding).
//!
//! All three come from one [`PenetrationModel`] implementation on the model's
//! parameter type (its checks, depth formula and own limits), so the order
//! of checks and the shared limits are the same for every model.
//!
//! [`Model`] wraps them for generic use: [`band`] over a soil's Table 1
//! range, and the design questions in [`design`]. Formulas and constants
//! follow the seed paper (Heibges & Sadegh-Azar) and REFERENCES.md §1; the
//! doubts (Young's branch jump and constant, Kar's α) are documented on the
//! modules [`young`](mod@young) and [`kar`](mod@kar).
#![warn(missing_docs)]

mod batch;
pub mod cavity_expansion;
pub mod design;
mod error;
mod impact;
pub mod kar;
pub mod limits;
mod model;
pub mod nose;
pub mod penetration;
pub mod petry;
pub mod poncelet;
pub mod rows;
pub mod schardin;
pub mod soils;
pub mod units;
pub mod young;

pub use cavity_expansion::{cavity_expansion, CavityExpansionParams};
pub use design::{required_thickness, stopping_speed};
pub use error::{FormulaError, Result};
pub use impact::{Estimate, Impact};
pub use kar::{kar, KarParams};
pub use limits::Limits;
pub use model::{band, Model, MODEL_NAMES};
pub use nose::NoseShape;
pub use penetration::PenetrationModel;
pub use petry::{petry, PetryParams};
pub use poncelet::{poncelet, PonceletParams};
pub use rows::{build_model, evaluate_row, nose_inputs, ModelInputs, Row, MODEL_IDS};
pub use schardin::{schardin, SchardinParams};
pub use soils::{soil, Soil, SOILS};
pub use young::{young, YoungParams, YoungVariant};
