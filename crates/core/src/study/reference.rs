//! What each variant is compared with, and the measures taken from a run.
//!
//! - [`Reference::Scene`]: the scene's `[reference]` (or a TOML file holding
//!   one): measured penetration depths `horizontal_m`, `vertical_m`,
//!   `normal_m`.
//! - [`Reference::Hertz`]: the analytic Hertz impact of a verification scene
//!   (two spheres, or one sphere against a plane wall, approaching head-on):
//!   `contact_time_s = 2 δ_max / v · I` with
//!   `δ_max = (15 m* v² / (16 E* √R*))^(2/5)` and
//!   `I = ∫₀¹ (1 − x^{5/2})^{−1/2} dx = (2/5) B(2/5, 1/2) = 1.4716375921623523`
//!   (REFERENCES.md §3), and `max_overlap_m = δ_max`.
//! - [`Reference::Bar`]: a flat-ended elastic bar striking a rigid plane
//!   ([`super::bar`]): `contact_time_s = 2 L / c0` and
//!   `rebound_speed_m_s = v0`.
//! - [`Reference::Finest`]: the variant with the smallest value of every
//!   varied key; errors against it are an *estimate* and flagged so.
//!
//! The error of a variant is the largest |relative error| over the measures
//! the reference gives (a reference value of 0 is skipped: no relative
//! error exists).

use super::bar::BarImpact;
use super::StudyError;
use crate::materials::{effective_youngs_modulus, Material};
use crate::scene::{ContactModelKind, ReferenceSpec, Scene, WallSpec};
use std::collections::BTreeMap;
use std::path::Path;

/// Measure name → value.
pub type Measures = BTreeMap<String, f64>;

/// `∫₀¹ (1 − x^{5/2})^{−1/2} dx = (2/5) Γ(2/5) Γ(1/2) / Γ(9/10)`.
pub const HERTZ_TIME_INTEGRAL: f64 = 1.471_637_592_162_352_3;

/// What the variants are compared with.
#[derive(Debug, Clone, PartialEq)]
pub enum Reference {
    /// Measured values (the scene's `[reference]` or a file's); `source` says whose.
    Scene {
        /// Measure → measured value.
        values: Measures,
        /// Where the values come from.
        source: String,
    },
    /// The analytic Hertz impact of a two-body verification scene.
    Hertz(HertzPair),
    /// The plane-wave solution of an elastic bar striking a rigid wall.
    Bar(BarImpact),
    /// The finest variant (an estimate).
    Finest,
}

/// A head-on Hertz impact: two spheres, or a sphere and a plane wall.
#[derive(Debug, Clone, PartialEq)]
pub struct HertzPair {
    /// `E*` \[Pa\].
    pub e_star: f64,
    /// `R*` \[m\].
    pub r_star: f64,
    /// `m*` \[kg\].
    pub m_star: f64,
    /// Approach speed along the line of centres \[m/s\].
    pub speed: f64,
    /// The second body: `None` for particle 1, or the plane (point, unit normal).
    pub plane: Option<([f64; 3], [f64; 3])>,
}

impl HertzPair {
    /// The pair of a verification scene; refuses any other scene, saying why.
    pub fn of_scene(scene: &Scene) -> Result<HertzPair, StudyError> {
        let bad = |m: &str| StudyError::Reference(format!("--reference hertz: {m}"));
        if scene.projectile.is_some() || scene.bed.is_some() || !scene.particle_files.is_empty() {
            return Err(bad(
                "needs a scene of [[particles]] only (no projectile, bed or particle files)",
            ));
        }
        let mat = |name: &str| {
            scene
                .materials
                .iter()
                .find(|m| m.name == name)
                .map(Material::from)
                .ok_or_else(|| bad(&format!("material `{name}` is not defined")))
        };
        let hertz_between = |a: &str, b: &str| {
            scene.interactions.iter().any(|i| {
                i.model == ContactModelKind::HertzMindlin
                    && ((i.materials[0] == a && i.materials[1] == b)
                        || (i.materials[0] == b && i.materials[1] == a))
            })
        };
        let mass = |r: f64, rho: f64| rho * 4.0 / 3.0 * std::f64::consts::PI * r.powi(3);
        let d = |a: [f64; 3], b: [f64; 3]| [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
        let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
        match (scene.particles.as_slice(), scene.walls.as_slice()) {
            ([p, q], []) => {
                if !hertz_between(&p.material, &q.material) {
                    return Err(bad("the two particles do not interact by hertz-mindlin"));
                }
                let (ma, mb) = (mat(&p.material)?, mat(&q.material)?);
                let n = d(p.position, q.position);
                let len = dot(n, n).sqrt();
                let speed = dot(d(q.velocity, p.velocity), n) / len;
                let (m1, m2) = (mass(p.radius, ma.density), mass(q.radius, mb.density));
                Self::checked(
                    effective_youngs_modulus(&ma, &mb),
                    p.radius * q.radius / (p.radius + q.radius),
                    m1 * m2 / (m1 + m2),
                    speed,
                    None,
                )
            }
            (
                [p],
                [WallSpec::Plane {
                    point,
                    normal,
                    material,
                }],
            ) => {
                if !hertz_between(&p.material, material) {
                    return Err(bad(
                        "the particle and the wall do not interact by hertz-mindlin",
                    ));
                }
                let (ma, mw) = (mat(&p.material)?, mat(material)?);
                let len = dot(*normal, *normal).sqrt();
                let n = normal.map(|x| x / len);
                Self::checked(
                    effective_youngs_modulus(&ma, &mw),
                    p.radius,
                    mass(p.radius, ma.density),
                    -dot(p.velocity, n),
                    Some((*point, n)),
                )
            }
            _ => Err(bad(
                "needs exactly two particles and no walls, or one particle and one plane wall",
            )),
        }
    }

    fn checked(
        e_star: f64,
        r_star: f64,
        m_star: f64,
        speed: f64,
        plane: Option<([f64; 3], [f64; 3])>,
    ) -> Result<HertzPair, StudyError> {
        if speed.is_nan() || speed <= 0.0 {
            return Err(StudyError::Reference(
                "--reference hertz: the bodies do not approach each other".into(),
            ));
        }
        Ok(HertzPair {
            e_star,
            r_star,
            m_star,
            speed,
            plane,
        })
    }

    /// `δ_max` \[m\] and the contact time \[s\] (see the module doc).
    pub fn exact(&self) -> (f64, f64) {
        let v = self.speed;
        let d = (15.0 * self.m_star * v * v / (16.0 * self.e_star * self.r_star.sqrt())).powf(0.4);
        (d, 2.0 * d / v * HERTZ_TIME_INTEGRAL)
    }

    /// The overlap of the pair in a state (positions, radii) \[m\].
    pub fn overlap(&self, x: &[[f64; 3]], r: &[f64]) -> f64 {
        match self.plane {
            Some((p, n)) => {
                r[0] - ((x[0][0] - p[0]) * n[0] + (x[0][1] - p[1]) * n[1] + (x[0][2] - p[2]) * n[2])
            }
            None => {
                let d: f64 = (0..3)
                    .map(|k| (x[1][k] - x[0][k]).powi(2))
                    .sum::<f64>()
                    .sqrt();
                r[0] + r[1] - d
            }
        }
    }
}

impl Reference {
    /// The reference named on the command line: `scene`, `hertz`, `bar`, `finest`,
    /// or a TOML file with a `[reference]` table; `None`: the scene's
    /// `[reference]` if it has one, else the finest variant.
    pub fn resolve(arg: Option<&str>, scene: &Scene) -> Result<Reference, StudyError> {
        match arg {
            None => Ok(match &scene.reference {
                Some(r) => Self::of_spec(r, "the scene's [reference]")?,
                None => Reference::Finest,
            }),
            Some("scene") => match &scene.reference {
                Some(r) => Self::of_spec(r, "the scene's [reference]"),
                None => Err(StudyError::Reference(
                    "--reference scene: the scene has no [reference] table; add one, or use --reference hertz|bar|finest|FILE.toml".into(),
                )),
            },
            Some("hertz") => Ok(Reference::Hertz(HertzPair::of_scene(scene)?)),
            Some("bar") => Ok(Reference::Bar(BarImpact::of_scene(scene)?)),
            Some("finest") => Ok(Reference::Finest),
            Some(file) => Self::from_file(Path::new(file)),
        }
    }

    fn from_file(path: &Path) -> Result<Reference, StudyError> {
        if !path.is_file() {
            return Err(StudyError::Reference(format!(
                "`{}` is neither scene, hertz, bar, finest nor an existing file (a TOML file with a [reference] table)",
                path.display()
            )));
        }
        #[derive(serde::Deserialize)]
        #[serde(deny_unknown_fields)]
        struct Doc {
            reference: ReferenceSpec,
        }
        let text = std::fs::read_to_string(path).map_err(|source| StudyError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        let doc: Doc = toml::from_str(&text).map_err(|e| {
            StudyError::Reference(format!("{}: {}", path.display(), e.message().trim()))
        })?;
        Self::of_spec(&doc.reference, &path.display().to_string())
    }

    fn of_spec(r: &ReferenceSpec, whose: &str) -> Result<Reference, StudyError> {
        let mut values = Measures::new();
        for (k, v) in [
            ("horizontal_m", r.horizontal_m),
            ("vertical_m", r.vertical_m),
            ("normal_m", r.normal_m),
        ] {
            if let Some(v) = v {
                values.insert(k.into(), v);
            }
        }
        if values.values().all(|&v| v == 0.0) {
            return Err(StudyError::Reference(format!(
                "{whose} gives no non-zero depth (horizontal_m, vertical_m, normal_m) to compare with"
            )));
        }
        let source = match &r.source {
            Some(s) => format!("{s} ({whose})"),
            None => whose.to_string(),
        };
        Ok(Reference::Scene { values, source })
    }

    /// The values compared with (`None` for [`Reference::Finest`], whose
    /// values come from a run).
    pub fn values(&self) -> Option<Measures> {
        match self {
            Reference::Scene { values, .. } => Some(values.clone()),
            Reference::Hertz(h) => {
                let (d, t) = h.exact();
                Some(Measures::from([
                    ("contact_time_s".to_string(), t),
                    ("max_overlap_m".to_string(), d),
                ]))
            }
            Reference::Bar(b) => Some(b.exact()),
            Reference::Finest => None,
        }
    }

    /// A short description for reports.
    pub fn describe(&self) -> String {
        match self {
            Reference::Scene { source, .. } => format!("measured: {source}"),
            Reference::Hertz(h) => format!(
                "analytic Hertz impact (E* = {:.4e} Pa, R* = {:.4e} m, m* = {:.4e} kg, v = {} m/s)",
                h.e_star, h.r_star, h.m_star, h.speed
            ),
            Reference::Bar(b) => format!(
                "elastic bar on a rigid wall, plane wave (L = {} m, c0 = {:.1} m/s, v0 = {} m/s): 2L/c0, rebound v0",
                b.length, b.c0, b.speed
            ),
            Reference::Finest => "the finest variant (errors are estimates)".into(),
        }
    }

    /// Whether errors against it are only estimates.
    pub fn is_estimate(&self) -> bool {
        matches!(self, Reference::Finest)
    }
}

/// Per measure the signed relative error `(got − reference) / reference`,
/// and their largest magnitude (see the module doc).
pub fn errors(got: &Measures, reference: &Measures) -> (Measures, Option<f64>) {
    let mut out = Measures::new();
    for (k, &r) in reference {
        if let Some(&g) = got.get(k) {
            if r != 0.0 && g.is_finite() {
                out.insert(k.clone(), (g - r) / r);
            }
        }
    }
    let worst = out
        .values()
        .map(|e| e.abs())
        .fold(None, |m: Option<f64>, e| Some(m.map_or(e, |m| m.max(e))));
    (out, worst)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hertz_time_integral_by_simpson() {
        // x = 1 − u² removes the end singularity: I = ∫₀¹ 2u / √(1 − (1−u²)^{5/2}) du.
        let n = 20_000;
        let h = 1.0 / n as f64;
        let f = |u: f64| {
            if u == 0.0 {
                2.0 / 2.5f64.sqrt()
            } else {
                2.0 * u / (1.0 - (1.0 - u * u).powf(2.5)).sqrt()
            }
        };
        let s: f64 = (0..=n)
            .map(|k| {
                let w = if k == 0 || k == n {
                    1.0
                } else if k % 2 == 1 {
                    4.0
                } else {
                    2.0
                };
                w * f(k as f64 * h)
            })
            .sum::<f64>()
            * h
            / 3.0;
        assert!((s - HERTZ_TIME_INTEGRAL).abs() < 1e-8, "{s}");
    }

    #[test]
    fn worst_relative_error_skips_zero_references() {
        let got = Measures::from([("a".into(), 1.1), ("b".into(), 0.5), ("c".into(), 3.0)]);
        let reference = Measures::from([("a".into(), 1.0), ("b".into(), 1.0), ("c".into(), 0.0)]);
        let (e, worst) = errors(&got, &reference);
        assert!((e["a"] - 0.1).abs() < 1e-12 && (e["b"] + 0.5).abs() < 1e-12);
        assert!(!e.contains_key("c"));
        assert_eq!(worst, Some(0.5));
    }
}
