//! Every model by its identifier for one projectile in one soil preset: the
//! rows that `soilpen formulas` prints and that a simulation's summary sets
//! beside its own depth (`[formulas]` in a scene).

use crate::cavity_expansion::CavityExpansionParams;
use crate::error::{FormulaError, Result};
use crate::impact::Impact;
use crate::kar::KarParams;
use crate::limits::Limits;
use crate::model::{band, Model};
use crate::nose::NoseShape;
use crate::soils::Soil;
use crate::young::YoungParams;
use serde::Serialize;

/// Everything needed to build the models for one projectile in one soil.
#[derive(Debug, Clone)]
pub struct ModelInputs {
    /// Young parameters, S to be filled from the soil unless `s_override`.
    pub young: YoungParams,
    /// Explicit S (else the soil's typical value).
    pub s_override: Option<f64>,
    /// Kar parameters, Y to be filled from the soil unless `y_override`.
    pub kar: KarParams,
    /// Explicit Y \[Pa\].
    pub y_override: Option<f64>,
    /// CRH for cavity expansion (hemisphere 0.5, ogive CRH; None for flat/cone).
    pub cavity_crh: Option<f64>,
}

impl ModelInputs {
    /// The inputs for a nose of Young coefficient `n` (cavity expansion:
    /// `cavity_crh`), the soil's typical S and Y, Young's 1997 constant and
    /// Kar's nose factor 0.72: what `soilpen formulas` uses by default.
    pub fn with_nose(n: f64, cavity_crh: Option<f64>) -> Self {
        Self {
            young: YoungParams {
                nose_coefficient: n,
                ..YoungParams::new(1.0)
            },
            s_override: None,
            kar: KarParams::new(1.0, 0.72),
            y_override: None,
            cavity_crh,
        }
    }
}

/// Model identifiers a case or the CLI knows.
pub const MODEL_IDS: [&str; 7] = [
    "young",
    "young_no_k",
    "kar",
    "petry",
    "schardin",
    "poncelet",
    "cavity_expansion",
];

/// Builds model `id` for `soil`: `Ok(None)` when the soil has no preset for
/// it (a row with a note), `Err` for an unknown id.
pub fn build_model(id: &str, soil: &Soil, inp: &ModelInputs) -> Result<Option<(Model, Limits)>> {
    let s = inp.s_override.unwrap_or(soil.s_number.typical);
    let none = Limits::NONE;
    Ok(match id {
        "young" => Some((
            Model::Young(YoungParams {
                s_number: s,
                mass_correction: true,
                ..inp.young
            }),
            none,
        )),
        "young_no_k" => Some((
            Model::Young(YoungParams {
                s_number: s,
                mass_correction: false,
                ..inp.young
            }),
            none,
        )),
        "kar" => Some((
            Model::Kar(KarParams {
                compressive_strength: inp.y_override.unwrap_or(soil.compressive_strength),
                ..inp.kar
            }),
            none,
        )),
        "petry" => Some((
            Model::Petry {
                k_petry: soil.k_petry.typical,
            },
            none,
        )),
        "schardin" => Some((
            Model::Schardin {
                k_schardin: soil.k_schardin.typical,
            },
            none,
        )),
        "poncelet" => soil
            .poncelet
            .map(|p| (Model::Poncelet(p), Limits::ILLUSTRATIVE_PARAMETERS)),
        "cavity_expansion" => match (soil.cavity_expansion, inp.cavity_crh) {
            (Some(c), Some(crh)) => Some((
                Model::CavityExpansion(CavityExpansionParams {
                    density: c.density,
                    shear_strength: c.shear_strength,
                    a: c.a,
                    b: c.b,
                    crh,
                }),
                Limits::ILLUSTRATIVE_PARAMETERS,
            )),
            _ => None,
        },
        other => return Err(FormulaError::UnknownModel(other.to_string())),
    })
}

/// Why a model has no row value, for the note column.
pub fn missing_note(id: &str, soil: &Soil) -> String {
    match id {
        "cavity_expansion" if soil.cavity_expansion.is_some() => {
            "needs a hemispherical or ogive nose (--nose hemisphere | ogive --crh X)".into()
        }
        _ => format!("no {id} parameters for {}", soil.name),
    }
}

/// One model's result for one impact.
#[derive(Debug, Serialize)]
pub struct Row {
    /// Model identifier.
    pub model: String,
    /// Depth [m], `None` where the model has no parameters for the soil.
    pub depth_m: Option<f64>,
    /// Band [m] over the soil's Table 1 range, where the model has a soil parameter.
    pub band_m: Option<[f64; 2]>,
    /// Violated limits.
    pub limits: Vec<&'static str>,
    /// Parameters used, or why there is no value.
    pub note: String,
}

/// Evaluates model `id` for `impact` in `soil` into a [`Row`].
pub fn evaluate_row(
    id: &str,
    soil: &Soil,
    inp: &ModelInputs,
    impact: &Impact,
    extra: Limits,
) -> Result<Row> {
    let Some((model, flags)) = build_model(id, soil, inp)? else {
        return Ok(Row {
            model: id.into(),
            depth_m: None,
            band_m: None,
            limits: vec![],
            note: missing_note(id, soil),
        });
    };
    let e = model.estimate(impact)?;
    let b = band(&model, soil, impact)?;
    Ok(Row {
        model: id.into(),
        depth_m: Some(e.depth),
        band_m: b.map(|(lo, hi)| [lo, hi]),
        limits: (e.limits | flags | extra).names(),
        note: describe(&model),
    })
}

fn describe(model: &Model) -> String {
    match model {
        Model::Young(p) => format!(
            "S={} N={:.3} K={} c={:.3e}",
            p.s_number,
            p.nose_coefficient,
            if p.mass_correction { "on" } else { "1" },
            p.variant.c()
        ),
        Model::Kar(p) => format!(
            "Y={} Pa N={} Ep/Es={} alpha={}",
            p.compressive_strength, p.nose_factor, p.modulus_ratio, p.alpha
        ),
        Model::Petry { k_petry } => format!("k={k_petry}"),
        Model::Schardin { k_schardin } => format!("k={k_schardin:e}"),
        Model::Poncelet(p) => format!("c0={:e} Pa c2={} kg/m3", p.c0, p.c2),
        Model::CavityExpansion(p) => format!(
            "rho={} tau0={:e} Pa A={} B={} CRH={}",
            p.density, p.shear_strength, p.a, p.b, p.crh
        ),
    }
}

/// Young's N and the cavity CRH from a nose description.
pub fn nose_inputs(
    nose: &str,
    crh: Option<f64>,
    nose_length: Option<f64>,
    diameter: f64,
    nose_coefficient: Option<f64>,
) -> Result<(f64, Option<f64>)> {
    let shape = NoseShape::from_name(nose, crh, nose_length, Some(diameter))?;
    let n = match nose_coefficient {
        Some(n) => n,
        None => shape.young_coefficient()?,
    };
    let cavity_crh = match shape {
        NoseShape::Hemisphere => Some(0.5),
        NoseShape::Ogive { crh } => Some(crh),
        _ => None,
    };
    Ok((n, cavity_crh))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::soils::SAND;
    use crate::young::young;

    #[test]
    fn a_row_is_the_model_function() {
        let imp = Impact::new(0.1, 0.03, 187.1);
        let (n, crh) = nose_inputs("hemisphere", None, None, 0.03, None).unwrap();
        let inp = ModelInputs::with_nose(n, crh);
        let row = evaluate_row("young_no_k", &SAND, &inp, &imp, Limits::NONE).unwrap();
        let p = YoungParams {
            s_number: SAND.s_number.typical,
            mass_correction: false,
            ..inp.young
        };
        assert_eq!(row.depth_m, Some(young(&imp, &p).unwrap().depth));
    }

    #[test]
    fn an_unknown_model_names_the_known_ones() {
        let inp = ModelInputs::with_nose(0.65, Some(0.5));
        let e = build_model("yung", &SAND, &inp).unwrap_err().to_string();
        assert!(e.contains("\"yung\"") && e.contains("young_no_k"), "{e}");
    }
}
