//! The TOML scene schema as serde structs. Every quantity is SI.
//!
//! Unknown keys are errors (`deny_unknown_fields`); defaults are documented
//! on each field. Validation beyond types lives in [`super::validate`].

use super::formulas_spec::FormulasSpec;
use super::output_spec::{OutputSpec, ReferenceSpec, SurfaceSpec};
use crate::bed::BedSpec;
use crate::projectile::ProjectileSpec;
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// A whole scene: what to simulate and for how long.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// Run control: duration, time step, gravity, threads.
    pub simulation: SimulationSection,
    /// Named materials (elastic constants and density).
    #[serde(default)]
    pub materials: Vec<MaterialSpec>,
    /// Contact laws between material pairs.
    #[serde(default)]
    pub interactions: Vec<InteractionSpec>,
    /// Particles listed one by one.
    #[serde(default)]
    pub particles: Vec<ParticleSpec>,
    /// Particles read from CSV files.
    #[serde(default)]
    pub particle_files: Vec<ParticleFileSpec>,
    /// Rigid walls.
    #[serde(default)]
    pub walls: Vec<WallSpec>,
    /// Grain crushing rules, one per crushable material (see
    /// [`crate::crushing`]). Default: no grain crushes.
    #[serde(default)]
    pub crushing: Vec<CrushingSpec>,
    /// The projectile fired into the particles. Default: none.
    #[serde(default)]
    pub projectile: Option<ProjectileSpec>,
    /// A soil bed generated to a target bulk density (see [`crate::bed`]);
    /// its grains follow the `[[particles]]` entries, before those of
    /// `[[particle_files]]`, and its container joins the walls. Default: none.
    #[serde(default)]
    pub bed: Option<BedSpec>,
    /// Output directory and recording intervals. Default: all defaults.
    #[serde(default)]
    pub output: OutputSpec,
    /// A measured result the summary compares the run with. Default: none.
    #[serde(default)]
    pub reference: Option<ReferenceSpec>,
    /// The undisturbed soil surface penetration is measured from. Default:
    /// the top of the bed, else of the particles, normal against gravity.
    #[serde(default)]
    pub surface: Option<SurfaceSpec>,
    /// Empirical formulas the summary sets beside the simulated depth.
    /// Default: none.
    #[serde(default)]
    pub formulas: Option<FormulasSpec>,
}

/// `[simulation]`: run control.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulationSection {
    /// Simulated time to run for \[s\].
    pub duration: f64,
    /// Time step: `"auto"` or a number \[s\]. Default `"auto"`.
    #[serde(default)]
    pub dt: TimeStepSpec,
    /// Fraction of the stable limit used when `dt = "auto"` (0 < f ≤ 1). Default 0.2.
    #[serde(default = "default_dt_safety")]
    pub dt_safety: f64,
    /// Gravitational acceleration \[m/s²\]. Default `[0, 0, -9.81]`.
    #[serde(default = "default_gravity")]
    pub gravity: [f64; 3],
    /// Worker threads; 0 = `RAYON_NUM_THREADS` if set, else all cores. Default 0.
    #[serde(default)]
    pub threads: usize,
    /// Verlet skin as a fraction of the largest particle radius. Default 0.2
    /// (measured choice: see `default_skin` in the source).
    #[serde(default = "default_skin")]
    pub skin: f64,
    /// Stability guard levels (warning and abort).
    #[serde(default)]
    pub guards: GuardSpec,
}

/// The time step: chosen by the engine or given by the user.
/// In TOML: `dt = "auto"` or `dt = 1.0e-7`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum TimeStepSpec {
    /// `dt = "auto"`: safety × the stable limit.
    #[default]
    Auto,
    /// A fixed time step \[s\]; refused if above the stable limit.
    Fixed(f64),
}

impl Serialize for TimeStepSpec {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            TimeStepSpec::Auto => s.serialize_str("auto"),
            TimeStepSpec::Fixed(dt) => s.serialize_f64(*dt),
        }
    }
}

impl<'de> Deserialize<'de> for TimeStepSpec {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Visitor;
        impl serde::de::Visitor<'_> for Visitor {
            type Value = TimeStepSpec;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("\"auto\" or a number of seconds")
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<Self::Value, E> {
                if v == "auto" {
                    Ok(TimeStepSpec::Auto)
                } else {
                    Err(E::custom(format!(
                        "dt must be \"auto\" or a number of seconds, not \"{v}\""
                    )))
                }
            }
            fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<Self::Value, E> {
                Ok(TimeStepSpec::Fixed(v))
            }
            fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<Self::Value, E> {
                Ok(TimeStepSpec::Fixed(v as f64))
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<Self::Value, E> {
                Ok(TimeStepSpec::Fixed(v as f64))
            }
        }
        d.deserialize_any(Visitor)
    }
}

/// Warning and abort levels of the stability guards.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GuardSpec {
    /// Overlap / radius above which a warning is recorded. Default 0.05.
    #[serde(default = "default_overlap_warn")]
    pub overlap_warn: f64,
    /// Overlap / radius above which the run aborts. Default 0.3.
    #[serde(default = "default_overlap_abort")]
    pub overlap_abort: f64,
    /// Relative energy growth (of the initial energy) in a scene without
    /// input above which a warning is recorded. Default 0.01.
    #[serde(default = "default_energy_warn")]
    pub energy_growth_warn: f64,
    /// Relative energy growth above which the run aborts. Default 0.5.
    #[serde(default = "default_energy_abort")]
    pub energy_growth_abort: f64,
    /// Axis-aligned domain `[xmin, ymin, zmin, xmax, ymax, zmax]` \[m\];
    /// a particle leaving it is removed from the run with a warning.
    /// Default: none (no domain check).
    #[serde(default)]
    pub domain: Option<[f64; 6]>,
}

impl Default for GuardSpec {
    fn default() -> Self {
        Self {
            overlap_warn: default_overlap_warn(),
            overlap_abort: default_overlap_abort(),
            energy_growth_warn: default_energy_warn(),
            energy_growth_abort: default_energy_abort(),
            domain: None,
        }
    }
}

/// `[[materials]]`: an isotropic elastic material.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialSpec {
    /// Unique name that interactions, particles and walls refer to.
    pub name: String,
    /// Young's modulus E \[Pa\]; may be huge (1e20) for a rigid wall.
    pub youngs_modulus: f64,
    /// Poisson's ratio ν (−1 < ν < 0.5).
    pub poisson_ratio: f64,
    /// Density ρ \[kg/m³\].
    pub density: f64,
    /// Initial yield stress σ_y0 \[Pa\]: makes the material elasto-plastic
    /// (J2, radial return) where a deformable projectile uses it.
    #[serde(default)]
    pub yield_stress: Option<f64>,
    /// Linear isotropic hardening modulus H \[Pa\] (default 0, with `yield_stress`).
    #[serde(default)]
    pub hardening_modulus: Option<f64>,
}

/// The contact law of an interaction.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ContactModelKind {
    /// Hertz normal force with a Mindlin no-slip tangential spring.
    HertzMindlin,
    /// Linear spring–dashpot (needs `normal_stiffness`, `tangential_stiffness`).
    Linear,
}

/// The rolling-resistance law of an interaction.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum RollingModelKind {
    /// Constant torque `μ_r R* |F_n|` opposing the relative rolling velocity.
    #[default]
    Constant,
    /// Elastic–plastic spring–dashpot (Ai et al. 2011 type), capped at `μ_r R* |F_n|`.
    SpringDashpot,
}

/// `[[interactions]]`: the contact law between two materials.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InteractionSpec {
    /// The two material names (order does not matter).
    pub materials: [String; 2],
    /// Contact law.
    pub model: ContactModelKind,
    /// Coefficient of restitution e (0 < e ≤ 1).
    pub restitution: f64,
    /// Coulomb friction coefficient μ (≥ 0). Default 0: no tangential force.
    #[serde(default)]
    pub friction: f64,
    /// Rolling friction coefficient μ_r (≥ 0). Default 0: no rolling terms.
    #[serde(default)]
    pub rolling_friction: f64,
    /// Rolling-resistance law. Default `"constant"`.
    #[serde(default)]
    pub rolling_model: RollingModelKind,
    /// Linear model: normal stiffness k_n \[N/m\].
    #[serde(default)]
    pub normal_stiffness: Option<f64>,
    /// Linear model: tangential stiffness k_t \[N/m\].
    #[serde(default)]
    pub tangential_stiffness: Option<f64>,
    /// Hertz–Mindlin only: limiting contact pressure p_y \[Pa\] of the
    /// elastic–perfectly-plastic normal law (Thornton 1997, see
    /// [`crate::contact::thornton`]). Absent: pure Hertz.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub yield_pressure: Option<f64>,
}

/// `[[particles]]`: one spherical particle.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParticleSpec {
    /// Centre \[m\].
    pub position: [f64; 3],
    /// Velocity \[m/s\]. Default 0.
    #[serde(default)]
    pub velocity: [f64; 3],
    /// Angular velocity \[rad/s\]. Default 0.
    #[serde(default)]
    pub angular_velocity: [f64; 3],
    /// Radius \[m\].
    pub radius: f64,
    /// Material name.
    pub material: String,
}

/// `[[particle_files]]`: particles from a CSV file with header
/// `x,y,z,radius[,vx,vy,vz]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParticleFileSpec {
    /// CSV path, relative to the scene file (from a dict: to the working directory).
    pub path: PathBuf,
    /// Material name for every particle of the file.
    pub material: String,
}

/// `[[walls]]`: a rigid wall, selected by `type`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "kebab-case", deny_unknown_fields)]
pub enum WallSpec {
    /// An infinite plane; particles live on the side the normal points to.
    Plane {
        /// A point on the plane \[m\].
        point: [f64; 3],
        /// Normal pointing into the particle side (normalised on load).
        normal: [f64; 3],
        /// Material name.
        material: String,
    },
    /// An axis-aligned box; particles live inside.
    Box {
        /// Lower corner \[m\].
        min: [f64; 3],
        /// Upper corner \[m\].
        max: [f64; 3],
        /// Leave out the top face (z = max\[2\]). Default false.
        #[serde(default)]
        open_top: bool,
        /// Material name.
        material: String,
    },
    /// An infinite circular cylinder; particles live inside.
    Cylinder {
        /// A point on the axis \[m\].
        point: [f64; 3],
        /// Axis direction (normalised on load).
        axis: [f64; 3],
        /// Inner radius \[m\].
        radius: f64,
        /// Material name.
        material: String,
    },
}

fn default_dt_safety() -> f64 {
    0.2
}
fn default_gravity() -> [f64; 3] {
    [0.0, 0.0, -9.81]
}
/// Default Verlet skin, 0.2 of the largest radius. Measured with callgrind on
/// the 50,000-grain bench bed (`cases/bench`, one thread), instructions per
/// particle-step with the rebuilds counted:
///
/// | skin | settled bed (50 steps) | shaken bed (±0.5 m/s, 1020 steps) | rebuilds (shaken) | bytes/particle |
/// |------|------|------|----|-----|
/// | 0.1  | 1546 | 1227 | 16 | 542 |
/// | 0.2  | 1579 | 1230 |  8 | 576 |
/// | 0.3  | 1608 | 1250 |  6 | 617 |
/// | 0.4  | 1634 | 1268 |  4 | 648 |
///
/// The settled bed rebuilds once in 1020 steps at 0.1 and never above (a
/// rebuild costs about 4,200 instructions per particle). 0.2 is within 2 % of
/// the best on both while a fast grain (impact ejecta) rebuilds the lists
/// half as often as at 0.1.
fn default_skin() -> f64 {
    0.2
}
fn default_overlap_warn() -> f64 {
    0.05
}
fn default_overlap_abort() -> f64 {
    0.3
}
fn default_energy_warn() -> f64 {
    0.01
}
fn default_energy_abort() -> f64 {
    0.5
}

/// `[[crushing]]`: a material whose grains crush (see [`crate::crushing`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CrushingSpec {
    /// The crushable material (a `[[materials]]` name).
    pub material: String,
    /// Grain strength σ_c \[Pa\]: a grain of diameter d crushes when its
    /// largest contact force exceeds σ_c d² (the single-particle crushing
    /// stress F/d² of Jaeger 1967).
    pub strength: f64,
    /// What a crushed grain becomes: `"lump"` (one smaller, denser grain
    /// of the same mass) or `"split"` (two fragments of the grain's
    /// density). Default `"lump"`.
    #[serde(default, skip_serializing_if = "FragmentModel::is_lump")]
    pub fragments: FragmentModel,
    /// Radius of a crushed grain over its radius before (0 < ratio < 1;
    /// mass and velocity kept), with `fragments = "lump"` only (`"split"`
    /// fixes it at 2^(-1/3) and refuses the key). Default
    /// ([`CrushingSpec::lump_ratio`]) 0.5.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius_ratio: Option<f64>,
    /// No grain crushes below this fraction of the smallest initial radius
    /// of its material (0 < ratio ≤ 1): the finest fragment represented.
    /// Default 0.25.
    #[serde(default = "default_crush_floor")]
    pub min_radius_ratio: f64,
}

/// `crushing.fragments`: what a crushed grain becomes (see [`crate::crushing`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum FragmentModel {
    /// One grain of the same mass at `radius_ratio` × the radius (denser).
    #[default]
    Lump,
    /// Two fragments of half the mass at 2^(-1/3) × the radius (the grain's
    /// density), inside the grain's sphere along its loading axis.
    Split,
}

impl FragmentModel {
    /// Whether this is the default, [`FragmentModel::Lump`].
    pub fn is_lump(&self) -> bool {
        *self == FragmentModel::Lump
    }
}

impl CrushingSpec {
    /// The lump model's radius ratio: `radius_ratio`, or 0.5 if not given.
    pub fn lump_ratio(&self) -> f64 {
        self.radius_ratio.unwrap_or(0.5)
    }
}

fn default_crush_floor() -> f64 {
    0.25
}
