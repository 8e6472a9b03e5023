//! The one error type of the crate: bad input, named by argument and valid range.

/// What went wrong when a formula was asked for a depth.
///
/// Every variant names the offending argument in the words of the public API
/// (`mass`, `velocity`, `crh`, ...) and says what would be valid, so that the
/// CLI and the Python binding can pass the message on unchanged.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FormulaError {
    /// A number outside its valid range (zero, negative, NaN, infinite, CRH < 0.5, ...).
    #[error("{name} = {value}{} is out of range: must be {valid}", at_index(*.index))]
    InvalidArgument {
        /// Argument name as the public API spells it.
        name: &'static str,
        /// The rejected value.
        value: f64,
        /// Element index when the argument was an array.
        index: Option<usize>,
        /// The valid range, in words (e.g. "finite and > 0 kg").
        valid: &'static str,
    },
    /// A nose shape name that is not one of the known shapes.
    #[error(
        "unknown nose shape {0:?}: expected one of \"flat\", \"hemisphere\", \"ogive\", \"cone\""
    )]
    UnknownNoseShape(String),
    /// A Young constant variant that does not exist.
    #[error("unknown Young variant {0:?}: expected \"young1997\" or \"seed\"")]
    UnknownVariant(String),
    /// A soil preset name that is not in Table 1.
    #[error("unknown soil {0:?}: expected one of \"clay\", \"sand\", \"rock\"")]
    UnknownSoil(String),
    /// A model name that is not known.
    #[error("unknown model {0:?}: expected one of {known}", known = crate::MODEL_IDS.join(", "))]
    UnknownModel(String),
    /// An argument that the chosen option needs was not given.
    #[error("{name} is required {context}")]
    MissingArgument {
        /// The missing argument.
        name: &'static str,
        /// When it is needed, e.g. "for nose shape \"cone\"".
        context: &'static str,
    },
    /// Arrays of a vectorised call have different lengths.
    #[error("{name} has {found} elements but {expected} were expected (arrays must have equal length after broadcasting)")]
    LengthMismatch {
        /// The argument whose length is wrong.
        name: &'static str,
        /// The common length.
        expected: usize,
        /// Its length.
        found: usize,
    },
    /// A model parameter that a soil preset does not provide.
    #[error("soil {soil:?} has no preset for {parameter}: give it explicitly")]
    NoPreset {
        /// The soil preset.
        soil: &'static str,
        /// The parameter it lacks.
        parameter: &'static str,
    },
}

fn at_index(index: Option<usize>) -> String {
    match index {
        Some(i) => format!(" (element {i})"),
        None => String::new(),
    }
}

/// Shorthand for results of this crate.
pub type Result<T> = std::result::Result<T, FormulaError>;

/// Checks that `value` is finite and strictly positive.
#[inline]
pub(crate) fn ensure_positive(
    name: &'static str,
    value: f64,
    index: Option<usize>,
    valid: &'static str,
) -> Result<()> {
    // `!(value > 0.0)` also catches NaN.
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(FormulaError::InvalidArgument {
            name,
            value,
            index,
            valid,
        })
    }
}

/// Checks every element of `values` with [`ensure_positive`].
pub(crate) fn ensure_all_positive(
    name: &'static str,
    values: &[f64],
    valid: &'static str,
) -> Result<()> {
    // One pass with a cheap test; only on failure do we look for the culprit.
    if values.iter().all(|v| v.is_finite() && *v > 0.0) {
        return Ok(());
    }
    for (i, v) in values.iter().enumerate() {
        ensure_positive(name, *v, Some(i), valid)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn message_names_argument_index_and_range() {
        let e = ensure_positive("mass", -1.0, Some(3), "finite and > 0 kg").unwrap_err();
        assert_eq!(
            e.to_string(),
            "mass = -1 (element 3) is out of range: must be finite and > 0 kg"
        );
    }

    #[test]
    fn nan_and_infinity_are_rejected() {
        assert!(ensure_positive("velocity", f64::NAN, None, "> 0").is_err());
        assert!(ensure_positive("velocity", f64::INFINITY, None, "> 0").is_err());
        assert!(ensure_positive("velocity", 0.0, None, "> 0").is_err());
        assert!(ensure_positive("velocity", 1e-300, None, "> 0").is_ok());
    }

    #[test]
    fn array_check_reports_first_bad_element() {
        let e = ensure_all_positive("diameter", &[0.1, 0.2, f64::NAN, -1.0], "> 0 m").unwrap_err();
        assert!(matches!(
            e,
            FormulaError::InvalidArgument { index: Some(2), .. }
        ));
    }
}
