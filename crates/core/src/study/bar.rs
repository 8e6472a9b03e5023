//! The elastic-bar reference (`--reference bar`) and the contact monitor
//! that measures a deformable projectile's impact on a wall.
//!
//! A flat-ended elastic bar of length `L` striking a rigid plane head-on at
//! `v0` (1-D stress, plane wave): the compressive front runs to the free end
//! and back, so the bar leaves the wall after `2 L / c0`, `c0 = √(E/ρ)`, with
//! its speed reversed, `v0` (REFERENCES.md §4). A bar of finite diameter
//! disperses the front (Pochhammer–Chree), so the contact time of a real bar
//! is slightly longer: keep `L/D` ≥ 10 and read errors below ~1 % as the
//! model's, not the mesh's.
//!
//! Measures (taken after every step): `contact_time_s`, from the first step
//! with a contact force on the projectile to the first step without one
//! after it (so ± one step), and `rebound_speed_m_s`, the centre of mass's
//! speed away from the wall at the end of the run.

use super::reference::Measures;
use super::StudyError;
use crate::projectile::{NoseKind, ProjectileKind, ProjectileShapeKind};
use crate::scene::{Scene, WallSpec};
use crate::Simulation;

/// A flat-ended elastic bar flying head-on onto a rigid plane.
#[derive(Debug, Clone, PartialEq)]
pub struct BarImpact {
    /// Bar length \[m\].
    pub length: f64,
    /// Bar wave speed `√(E/ρ)` \[m/s\].
    pub c0: f64,
    /// Approach speed along the wall normal \[m/s\].
    pub speed: f64,
    /// Unit normal of the plane (into the bar's side).
    pub normal: [f64; 3],
}

/// A wall counts as rigid when its modulus is at least this many times the bar's.
const RIGID_RATIO: f64 = 1e3;

impl BarImpact {
    /// The bar impact of `scene`; refuses any other scene, saying why.
    pub fn of_scene(scene: &Scene) -> Result<BarImpact, StudyError> {
        let bad = |m: &str| StudyError::Reference(format!("--reference bar: {m}"));
        let p = scene
            .projectile
            .as_ref()
            .ok_or_else(|| bad("needs a [projectile] (kind = \"deformable\")"))?;
        if p.kind != ProjectileKind::Deformable
            || p.shape != ProjectileShapeKind::Cylinder
            || p.nose != NoseKind::Flat
            || p.mesh.is_some()
        {
            return Err(bad(
                "needs a deformable cylinder with a flat nose from the built-in mesher (kind = \"deformable\", shape = \"cylinder\", nose = \"flat\", no mesh file)",
            ));
        }
        if scene.bed.is_some() || !scene.particles.is_empty() || !scene.particle_files.is_empty() {
            return Err(bad(
                "needs a scene without particles (the bar and one plane wall)",
            ));
        }
        let (wall_mat, normal) = match scene.walls.as_slice() {
            [WallSpec::Plane {
                normal, material, ..
            }] => (material, *normal),
            _ => return Err(bad("needs exactly one wall, a plane")),
        };
        let mat = |name: &str| {
            scene
                .materials
                .iter()
                .find(|m| m.name == name)
                .ok_or_else(|| bad(&format!("material `{name}` is not defined")))
        };
        let (bar, wall) = (mat(&p.material)?, mat(wall_mat)?);
        if bar.yield_stress.is_some() {
            return Err(bad(&format!(
                "the bar's material `{}` has a yield_stress: the reference is elastic",
                bar.name
            )));
        }
        if wall.youngs_modulus < RIGID_RATIO * bar.youngs_modulus {
            return Err(bad(&format!(
                "the wall's material `{}` (E = {:e} Pa) is not rigid next to the bar's (E = {:e} Pa); give it at least {RIGID_RATIO:e} times the bar's modulus",
                wall.name, wall.youngs_modulus, bar.youngs_modulus
            )));
        }
        let length = p.length.ok_or_else(|| bad("the cylinder needs a length"))?;
        let len = (normal[0] * normal[0] + normal[1] * normal[1] + normal[2] * normal[2]).sqrt();
        let n = normal.map(|x| x / len);
        let v = p.velocity;
        let speed = -(v[0] * n[0] + v[1] * n[1] + v[2] * n[2]);
        if speed.is_nan() || speed <= 0.0 {
            return Err(bad("the bar does not approach the wall"));
        }
        Ok(BarImpact {
            length,
            c0: (bar.youngs_modulus / bar.density).sqrt(),
            speed,
            normal: n,
        })
    }

    /// The exact values: contact time `2 L / c0` and rebound speed `v0`.
    pub fn exact(&self) -> Measures {
        Measures::from([
            ("contact_time_s".to_string(), 2.0 * self.length / self.c0),
            ("rebound_speed_m_s".to_string(), self.speed),
        ])
    }
}

/// Tracks the projectile's first wall contact after every step.
#[derive(Debug, Default)]
pub struct BarMonitor {
    start: Option<f64>,
    end: Option<f64>,
    rebound: Option<f64>,
}

impl BarMonitor {
    /// Looks at the state after a step.
    pub fn observe(&mut self, bar: &BarImpact, sim: &Simulation) {
        let touching = sim
            .projectile_force()
            .is_some_and(|f| f.iter().any(|&x| x != 0.0));
        let t = sim.time();
        if touching && self.start.is_none() {
            self.start = Some(t);
        } else if !touching && self.start.is_some() && self.end.is_none() {
            self.end = Some(t);
        }
        if let Some(v) = sim.projectile_velocity() {
            let n = bar.normal;
            self.rebound = Some(v[0] * n[0] + v[1] * n[1] + v[2] * n[2]);
        }
    }

    /// The measures taken (see the module doc).
    pub fn measures(&self, out: &mut Measures) {
        if let (Some(a), Some(b)) = (self.start, self.end) {
            out.insert("contact_time_s".into(), b - a);
            if let Some(r) = self.rebound {
                out.insert("rebound_speed_m_s".into(), r);
            }
        }
    }
}
