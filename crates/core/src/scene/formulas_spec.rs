//! `[formulas]`: the empirical formulas set beside the simulation.
//!
//! ```toml
//! [formulas]
//! soil = "sand"                          # a soil preset of the seed's Table 1: clay | sand | rock
//! models = ["young_no_k", "petry"]       # optional; default: every model
//! s_number = 5.0                         # optional; Young's S (default: the preset's)
//! ```
//!
//! The run's summary then holds, under `formulas`, each model's depth for
//! the scene's projectile (mass, diameter, nose) at its impact speed,
//! with the band over the preset's Table 1 range and the application limits
//! the impact violates ([`crate::output::formulas`]).

use super::{Scene, SceneError};
use serde::{Deserialize, Serialize};

/// `[formulas]`: which empirical models the summary sets beside the run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FormulasSpec {
    /// Soil preset of the seed's Table 1: `"clay"`, `"sand"` or `"rock"`.
    pub soil: String,
    /// Model identifiers (`soilpen formulas` names them). Default: all.
    #[serde(default)]
    pub models: Option<Vec<String>>,
    /// Young's soil number S. Default: the preset's typical value.
    #[serde(default)]
    pub s_number: Option<f64>,
}

impl FormulasSpec {
    /// The models to evaluate, in order.
    pub fn model_ids(&self) -> Vec<String> {
        match &self.models {
            Some(m) => m.clone(),
            None => soilpen_formulas::MODEL_IDS
                .iter()
                .map(|s| s.to_string())
                .collect(),
        }
    }
}

impl Scene {
    /// `[formulas]`: a known soil and models, a valid S, and a projectile to
    /// apply them to.
    pub(crate) fn validate_formulas(&self) -> Result<(), SceneError> {
        let Some(f) = &self.formulas else {
            return Ok(());
        };
        soilpen_formulas::soil(&f.soil)
            .map_err(|e| SceneError::invalid("formulas.soil", e.to_string()))?;
        for (i, m) in f.models.iter().flatten().enumerate() {
            if !soilpen_formulas::MODEL_IDS.contains(&m.as_str()) {
                return Err(SceneError::invalid(
                    format!("formulas.models[{i}]"),
                    format!(
                        "unknown model {m:?}; expected one of {}",
                        soilpen_formulas::MODEL_IDS.join(", ")
                    ),
                ));
            }
        }
        if let Some(s) = f.s_number.filter(|s| !(s.is_finite() && *s > 0.0)) {
            return Err(SceneError::invalid(
                "formulas.s_number",
                format!("{s} is not valid; expected Young's soil number S, finite and > 0"),
            ));
        }
        let Some(p) = &self.projectile else {
            return Err(SceneError::invalid(
                "formulas",
                "the formulas need a [projectile] to apply to; add one or remove [formulas]",
            ));
        };
        crate::output::formulas::FormulasPlan::new(f, p).map(|_| ())
    }
}
