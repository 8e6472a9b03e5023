//! The rigid projectile in the time loop: candidates, contact forces with
//! exact reaction, the body's velocity-Verlet steps, books and trajectory.
//!
//! One step, interleaved with the particles' (see [`crate::sim`]):
//! 1. kick `body.kick(F_p, T_p, g, dt/2)` with the forces of the last step;
//! 2. drift `body.drift(dt)`, then the predicted full-step velocities
//!    [`RigidBody::predicted`] that the contact laws see (as the particles'
//!    `velocity_pred`);
//! 3. candidates rebuilt if the particles were re-sorted (internal indices
//!    changed) or the projectile moved more than half the skin `s` since the
//!    last build;
//! 4. with the particle forces: every candidate's contact through the law of
//!    its material pair ([`super::contact::particle_contact`], one
//!    monomorphised kernel per law class, one virtual call per class and
//!    step), evaluated in parallel into one slot per candidate; the reaction
//!    summed in ascending internal particle index onto `F_p`, `T_p`, and each
//!    particle's share added to its force and torque after its own contacts
//!    and partner shares — fixed orders, so the sums do not depend on the
//!    thread count;
//! 5. kick with the new `F_p`, `T_p`.
//!
//! **Candidates** are the active particles with `|x_i − x_p| < R_b + r_i +
//! 1.5 s` (`R_b` the shape's bounding radius about the centre of mass). The
//! margin holds until the next build: a particle moves at most `s/2` between
//! particle rebuilds (else the particles rebuild, and so do the candidates),
//! hence at most `s` since the candidate build; the projectile at most `s/2`.
//!
//! **History** (tangential spring, rolling angle) lives with each candidate
//! and follows its particle's input id across builds; it is cleared when the
//! contact opens, as the particle kernel does.
//!
//! **Books**: the contact stats (elastic energy, damping, friction, rolling
//! dissipation, contact count, largest overlap / grain radius with the
//! particle) are merged into the step's stats, so the overlap guard and the
//! energy balance cover the projectile contacts; the body's kinetic energy
//! and the work of gravity on it, `m_p g·(x_p − x_p0)`, enter the report
//! through [`crate::energy::EnergyReport::add_body`].
//!
//! **Not modelled here**: projectile–wall contact (the projectile passes
//! through walls; no projectile–wall law is asked for; the run warns when
//! its surface reaches a wall, [`ProjectileCoupling::wall_reached`]), and
//! the projectile leaving `guards.domain` (it is not removed).

use super::contact::{
    contact_input, last_spin_of, particle_contact, ParticleKinematics, ProjectileContact,
    ProjectileKinematics,
};
use super::measures::{PenetrationMeasures, ProjectileExtent, SurfacePlane};
use super::rigid::RigidBody;
use super::shape::{Geometry, Shape};
use super::spec::ProjectileSpec;
use super::trajectory::Trajectory;
use crate::contact::hertz_mindlin::hertz_impact;
use crate::contact::kernel::re_evaluate;
use crate::contact::rolling::book_last_work;
use crate::contact::thornton::unloading_contact_time;
use crate::contact::{ContactStats, NormalLaw, RollingMode, TangentialMode, V3};
use crate::error::StabilityError;
use crate::materials::{LawClass, MaterialTable, PairParams};
use crate::particles::ParticleStore;
use crate::scene::{ContactModelKind, SceneError};
use crate::timestep::stiff::{stiff_contact, StiffContact, DRIVEN_COORDINATION};
use crate::walls::WallFace;
use crate::EngineError;
use nalgebra::UnitQuaternion;
use rayon::prelude::*;
use std::marker::PhantomData;

mod checkpoint;

/// Candidates per parallel task (below this the contacts run on one thread).
const MIN_PER_TASK: usize = 64;

/// A particle near the projectile, and the history of its contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Candidate {
    /// Internal index of the particle (valid until the next particle rebuild).
    pub index: u32,
    /// Input index of the particle (the history's key).
    pub id: u32,
    /// Tangential spring ξ \[m\] (friction classes).
    pub hist_t: V3,
    /// Rolling angle \[rad\] (spring–dashpot rolling).
    pub hist_r: V3,
    /// Rolling torque on the particle of the last step \[N·m\], its work
    /// not yet booked (rolling classes; see [`crate::contact::rolling`]).
    pub hist_m: V3,
    /// Largest overlap δ_max \[m\] (elastic–plastic normal law; see
    /// [`crate::contact::thornton`]).
    pub hist_n: f64,
}

/// The projectile's whole evolving state, in one place for checkpoints:
/// the body (x, v, q, L), the last contact force and torque on it, and the
/// contact histories.
#[derive(Debug, Clone, PartialEq)]
pub struct ProjectileState {
    /// The rigid body.
    pub body: RigidBody,
    /// Contact force on the projectile of the last step \[N\].
    pub force: V3,
    /// Contact torque about its centre of mass of the last step \[N·m\].
    pub torque: V3,
    /// Particles near it, ascending internal index, with their histories.
    pub candidates: Vec<Candidate>,
}

impl ProjectileState {
    /// Non-zero histories `(input id, ξ, rolling angle, last rolling
    /// torque, δ_max)`, ascending id: the part of the candidates that a
    /// restart must restore.
    pub fn history(&self) -> Vec<(u32, V3, V3, V3, f64)> {
        let z = V3::zeros();
        let mut h: Vec<_> = self
            .candidates
            .iter()
            .filter(|c| c.hist_t != z || c.hist_r != z || c.hist_m != z || c.hist_n != 0.0)
            .map(|c| (c.id, c.hist_t, c.hist_r, c.hist_m, c.hist_n))
            .collect();
        h.sort_unstable_by_key(|e| e.0);
        h
    }
}

/// One sample of the projectile's motion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProjectileSample {
    /// Time \[s\].
    pub time: f64,
    /// Centre of mass \[m\].
    pub position: [f64; 3],
    /// Velocity of the centre of mass \[m/s\].
    pub velocity: [f64; 3],
    /// Contact force on the projectile \[N\] (gravity excluded).
    pub force: [f64; 3],
}

/// Force and torque sums of re-evaluated contacts (grain crushing), each
/// contact's times `sign`: on the particles (internal order) and on the
/// projectile.
pub struct MarkedReactions<'a> {
    /// Factor of every contribution (−1: remove the old contacts, +1: add the new).
    pub sign: f64,
    /// Time step of the dissipation evaluation \[s\].
    pub dt: f64,
    /// Per particle \[N\].
    pub force: &'a mut [V3],
    /// Per particle \[N·m\].
    pub torque: &'a mut [V3],
    /// On the projectile \[N\].
    pub body_force: V3,
    /// On the projectile about its centre of mass \[N·m\].
    pub body_torque: V3,
}

/// One candidate's result of this step.
#[derive(Debug, Clone, Copy, Default)]
struct Slot {
    contact: Option<ProjectileContact>,
    stats: ContactStats,
}

/// The projectile contacts of one law class, behind one virtual call per step.
trait ProjectileClass: Send + Sync {
    /// Whether the class makes torque on the particles.
    fn torque(&self) -> bool;
    /// Fills the slots of the candidates whose material this class serves.
    fn compute(
        &self,
        shape: &Shape,
        body: &ProjectileKinematics,
        p: &ParticleStore,
        cands: &mut [Candidate],
        out: &mut [Slot],
        dt: f64,
    );
    /// The touching contacts of the `marked` candidates of this class's
    /// materials at the current state: adds `sign ×` their forces and
    /// torques to `acc` and returns their stored spring energy as the books
    /// count it; histories are copied, not changed (see
    /// [`crate::contact::kernel::ContactClass::marked_contacts`]).
    fn marked_contacts(
        &self,
        shape: &Shape,
        body: &ProjectileKinematics,
        p: &ParticleStore,
        cands: &[Candidate],
        marked: &[bool],
        acc: &mut MarkedReactions,
    ) -> (f64, ContactStats);
}

struct ClassKernel<L, T, R> {
    params: Vec<PairParams>,
    /// `param_of[particle material]`: index into `params` (`u32::MAX`: other class).
    param_of: Vec<u32>,
    _law: PhantomData<(L, T, R)>,
}

impl<L: NormalLaw, T: TangentialMode, R: RollingMode> ProjectileClass for ClassKernel<L, T, R> {
    fn torque(&self) -> bool {
        T::ACTIVE || R::ACTIVE
    }

    fn compute(
        &self,
        shape: &Shape,
        body: &ProjectileKinematics,
        p: &ParticleStore,
        cands: &mut [Candidate],
        out: &mut [Slot],
        dt: f64,
    ) {
        cands
            .par_iter_mut()
            .zip(out.par_iter_mut())
            .with_min_len(MIN_PER_TASK)
            .for_each(|(c, slot)| {
                let i = c.index as usize;
                let k = self.param_of[p.material[i] as usize];
                if k == u32::MAX {
                    return;
                }
                let particle = ParticleKinematics::of(p, i);
                let mut stats = ContactStats::default();
                let contact = particle_contact::<L, T, R>(
                    &self.params[k as usize],
                    shape,
                    &particle,
                    body,
                    &mut c.hist_t,
                    &mut c.hist_r,
                    &mut c.hist_m,
                    &mut c.hist_n,
                    dt,
                    &mut stats,
                );
                if contact.is_none() {
                    c.hist_t = V3::zeros();
                    c.hist_r = V3::zeros();
                    c.hist_n = 0.0;
                    if R::ACTIVE && c.hist_m != V3::zeros() {
                        let w_last = last_spin_of(&particle, body);
                        book_last_work(&mut c.hist_m, &w_last, dt, &mut stats);
                    }
                }
                *slot = Slot { contact, stats };
            });
    }

    fn marked_contacts(
        &self,
        shape: &Shape,
        body: &ProjectileKinematics,
        p: &ParticleStore,
        cands: &[Candidate],
        marked: &[bool],
        acc: &mut MarkedReactions,
    ) -> (f64, ContactStats) {
        let mut stats = ContactStats::default();
        let mut step = ContactStats::default();
        for c in cands.iter().filter(|c| marked[c.index as usize]) {
            let i = c.index as usize;
            let k = self.param_of[p.material[i] as usize];
            if k == u32::MAX {
                continue;
            }
            let particle = ParticleKinematics::of(p, i);
            let Some((input, touch)) = contact_input::<T, R>(shape, &particle, body) else {
                continue;
            };
            let h = (c.hist_t, c.hist_r, c.hist_m, c.hist_n);
            let params = &self.params[k as usize];
            let ((f, t_i, _), d) = re_evaluate::<L, T, R>(params, &input, h, acc.dt, &mut stats);
            let k = touch.contact(&input, f, t_i);
            let sign = acc.sign;
            acc.force[i] += k.force * sign;
            if T::ACTIVE || R::ACTIVE {
                acc.torque[i] += k.torque * sign;
            }
            acc.body_force += k.reaction_force * sign;
            acc.body_torque += k.reaction_torque * sign;
            step.damping += d;
        }
        (stats.elastic + stats.friction + stats.rolling, step)
    }
}

/// The projectile kernel of a law class, monomorphised (as [`crate::contact::kernel::make_class`]).
fn make_class(
    class: LawClass,
    params: Vec<PairParams>,
    param_of: Vec<u32>,
) -> Box<dyn ProjectileClass> {
    macro_rules! k {
        ($l:ty, $t:ty, $r:ty) => {
            Box::new(ClassKernel::<$l, $t, $r> {
                params,
                param_of,
                _law: PhantomData,
            })
        };
    }
    crate::contact::dispatch_law_class!(class, k)
}

/// The first multiple of `interval` after `time` (a time within 1e-9
/// interval of a multiple counts as on it); `time` itself for interval 0.
pub(crate) fn next_multiple(time: f64, interval: f64) -> f64 {
    if interval > 0.0 {
        ((time / interval + 1e-9).floor() + 1.0) * interval
    } else {
        time
    }
}

/// The first particle (by position in `particles`) that the shape at `x`,
/// `q` overlaps, with the overlap \[m\].
pub fn first_overlap(
    shape: &Shape,
    x: &V3,
    q: &UnitQuaternion<f64>,
    particles: impl IntoIterator<Item = (V3, f64)>,
) -> Option<(usize, f64)> {
    let reach = shape.bounding_radius();
    particles.into_iter().enumerate().find_map(|(i, (c, r))| {
        let d = c - x;
        if d.norm() >= reach + r {
            return None;
        }
        let gap = shape.signed_distance(&q.inverse_transform_vector(&d)) - r;
        (gap <= 0.0).then_some((i, -gap))
    })
}

/// The rigid projectile coupled to the particles (see the module notes).
pub struct ProjectileCoupling {
    state: ProjectileState,
    shape: Shape,
    material: u32,
    classes: Vec<Box<dyn ProjectileClass>>,
    torque_on_particles: bool,
    skin: f64,
    /// Projectile centre at the last candidate build.
    at_build: V3,
    predicted: (V3, V3),
    slots: Vec<Slot>,
    stats: ContactStats,
    initial_position: V3,
    initial_orientation: UnitQuaternion<f64>,
    diameter: f64,
    /// Smallest active particle radius (displacement guard) \[m\].
    r_min: f64,
    track: Trajectory,
}

impl ProjectileCoupling {
    /// The projectile of `spec` among `particles` (input order); `skin` is
    /// the particles' Verlet skin \[m\], `duration` sets the default sampling
    /// interval (duration / 2000). Refuses a projectile overlapping a particle.
    pub fn new(
        spec: &ProjectileSpec,
        table: &MaterialTable,
        particles: &ParticleStore,
        skin: f64,
        duration: f64,
    ) -> Result<Self, EngineError> {
        let material = table.index(&spec.material).ok_or_else(|| {
            SceneError::invalid(
                "projectile.material",
                format!("unknown material \"{}\"", spec.material),
            )
        })?;
        let density = table.materials[material].density;
        let (body, shape) = spec.rigid_body("projectile", density)?;
        let pos = particles.position.iter().copied();
        let near = first_overlap(
            &shape,
            &body.position,
            &body.orientation,
            pos.zip(particles.radius.iter().copied()),
        );
        if let Some((k, overlap)) = near {
            return Err(SceneError::invalid(
                "projectile.position",
                format!(
                    "the projectile starts inside the bed: it overlaps particle {} by {overlap:.3e} m; start it clear of the particles (e.g. a standoff above the surface)",
                    particles.id[k]
                ),
            )
            .into());
        }
        let classes: Vec<_> = table
            .classes_against(material, |_, law| law.params)
            .into_iter()
            .map(|(k, params, param_of)| make_class(k, params, param_of))
            .collect();
        let diameter = match shape.geometry() {
            Geometry::Sphere { diameter } | Geometry::Cylinder { diameter, .. } => diameter,
        };
        let r_min = particles
            .radius
            .iter()
            .zip(&particles.active)
            .filter(|(_, &a)| a)
            .fold(f64::INFINITY, |a, (&r, _)| a.min(r));
        let mut s = Self {
            torque_on_particles: classes.iter().any(|c| c.torque()),
            classes,
            state: ProjectileState {
                body: body.clone(),
                force: V3::zeros(),
                torque: V3::zeros(),
                candidates: Vec::new(),
            },
            shape,
            material: material as u32,
            skin,
            at_build: body.position,
            predicted: (body.velocity, body.angular_velocity()),
            slots: Vec::new(),
            stats: ContactStats::default(),
            initial_position: body.position,
            initial_orientation: body.orientation,
            diameter,
            r_min,
            track: Trajectory::new(duration / 2000.0),
        };
        s.record(0.0);
        Ok(s)
    }

    /// Whether some projectile law makes torque on the particles (rotation
    /// must then be integrated).
    pub fn makes_torque(&self) -> bool {
        self.torque_on_particles
    }

    /// Stable-step limits of the projectile–grain pairs `(t, why)` \[s\]:
    /// the Hertz contact time `2.8683 (m*²/(R* E*² v))^(1/5)` (linear: `π
    /// √(m*/k_n)`) of the smallest grain of each material, with `m* = m m_p
    /// /(m + m_p)`, `R* = r R/(r + R)` for a sphere of radius R and `r/2`
    /// for a shape with edges or tips (the cap of
    /// [`super::contact::effective_radius`]), at the approach speed `v =
    /// |v_p| + |ω_p| R_b + max |v_i|` of the initial state.
    pub fn time_step_limits(&self, p: &ParticleStore, table: &MaterialTable) -> Vec<(f64, String)> {
        let (smallest, v) = self.smallest_and_approach(p, table);
        let b = &self.state.body;
        let mut out = Vec::new();
        for (a, s) in smallest.iter().enumerate() {
            let (Some((r, m)), Some(l)) = (s, table.law_of(a, self.material as usize)) else {
                continue;
            };
            let law = &table.laws[l];
            let r_star = self.effective_radius(*r);
            let m_star = m * b.mass / (m + b.mass);
            match law.class.model {
                ContactModelKind::HertzMindlin if v > 0.0 => {
                    let (_, _, tc) = hertz_impact(law.params.e_star, r_star, m_star, v);
                    out.push((
                        tc,
                        format!(
                            "Hertz contact time at {v:.3} m/s ({}, projectile, R* = {r_star:.3e} m)",
                            law.label
                        ),
                    ));
                    if law.class.plastic {
                        let p = &law.params;
                        let tc =
                            unloading_contact_time(p.yield_pressure, p.e_star, r_star, m_star, v);
                        out.push((
                            tc,
                            format!(
                                "elastic–plastic unloading contact time at {v:.3} m/s ({}, projectile)",
                                law.label
                            ),
                        ));
                    }
                }
                ContactModelKind::HertzMindlin => {}
                ContactModelKind::Linear => {
                    let tc = std::f64::consts::PI * (m_star / law.params.k_n).sqrt();
                    out.push((
                        tc,
                        format!("linear contact time ({}, projectile)", law.label),
                    ));
                }
            }
        }
        out
    }

    /// The stiffest contact state of each grain material against the
    /// projectile ([`crate::timestep::stiff`]): the grain (smallest of its
    /// material) struck at the approach speed of [`Self::time_step_limits`],
    /// the projectile's share of the inverse masses neglected beside a
    /// grain's (`m*` keeps it), the overlap capped at `overlap_cap` × the
    /// grain radius, driven ([`DRIVEN_COORDINATION`]). Each with what it
    /// is, for the step's reason.
    pub fn stiff_contacts(
        &self,
        p: &ParticleStore,
        table: &MaterialTable,
        overlap_cap: f64,
    ) -> Vec<(StiffContact, String)> {
        let (smallest, v) = self.smallest_and_approach(p, table);
        let mass = self.state.body.mass;
        let mut out = Vec::new();
        for (a, s) in smallest.iter().enumerate() {
            let (Some((r, m)), Some(l)) = (s, table.law_of(a, self.material as usize)) else {
                continue;
            };
            let law = &table.laws[l];
            let m_star = m * mass / (m + mass);
            let r_star = self.effective_radius(*r);
            let z = DRIVEN_COORDINATION;
            if let Some(c) = stiff_contact(law, (*m, *r), None, r_star, m_star, v, overlap_cap, z) {
                out.push((c, format!("{}, projectile, at {v:.3} m/s", law.label)));
            }
        }
        out
    }

    /// Smallest active grain `(radius, mass)` of each material and the
    /// approach speed `|v_p| + |ω_p| R_b + max |v_i|` \[m/s\].
    fn smallest_and_approach(
        &self,
        p: &ParticleStore,
        table: &MaterialTable,
    ) -> (Vec<Option<(f64, f64)>>, f64) {
        let mut smallest: Vec<Option<(f64, f64)>> = vec![None; table.materials.len()];
        let mut vmax = 0.0f64;
        for k in (0..p.len()).filter(|&k| p.active[k]) {
            let m = p.material[k] as usize;
            if smallest[m].is_none_or(|(r0, _)| p.radius[k] < r0) {
                smallest[m] = Some((p.radius[k], p.mass[k]));
            }
            vmax = vmax.max(p.velocity[k].norm());
        }
        let b = &self.state.body;
        let v =
            b.velocity.norm() + b.angular_velocity().norm() * self.shape.bounding_radius() + vmax;
        (smallest, v)
    }

    /// `R*` of a grain of radius `r` against the projectile: `r R/(r + R)`
    /// for a sphere of radius R, `r/2` for a shape with edges or tips.
    fn effective_radius(&self, r: f64) -> f64 {
        match self.shape.geometry() {
            Geometry::Sphere { diameter } => {
                let big = 0.5 * diameter;
                r * big / (r + big)
            }
            Geometry::Cylinder { .. } => 0.5 * r,
        }
    }

    /// First and second kick: `v += (F_p/m + g) h`, `L += T_p h`.
    pub fn kick(&mut self, g: &V3, h: f64) {
        let s = &mut self.state;
        s.body.kick(&s.force, &s.torque, g, h);
    }

    /// Drift over `dt` and the predicted full-step velocities; aborts on a
    /// non-finite state or a step longer than the smallest grain radius
    /// (the projectile could pass through a grain).
    pub fn drift(&mut self, g: &V3, dt: f64, step: u64, time: f64) -> Result<(), StabilityError> {
        let s = &mut self.state;
        let x0 = s.body.position;
        s.body.drift(dt);
        self.predicted = s.body.predicted(&s.force, &s.torque, g, 0.5 * dt);
        let b = &s.body;
        let finite = |v: &V3| v.iter().all(|x| x.is_finite());
        if !(finite(&b.position) && finite(&b.velocity) && finite(&b.angular_momentum)) {
            return Err(StabilityError {
                quantity: "non-finite state".into(),
                particle: None,
                step,
                time,
                value: f64::NAN,
                limit: 0.0,
                message: format!(
                    "non-finite projectile state at step {step} (t = {time:.6e} s); the run is unstable (reduce dt)"
                ),
            });
        }
        let disp = (b.position - x0).norm();
        if disp > self.r_min {
            return Err(StabilityError {
                quantity: "projectile displacement per step".into(),
                particle: None,
                step,
                time,
                value: disp,
                limit: self.r_min,
                message: format!(
                    "projectile displacement per step is {disp:.4e} m at step {step} (t = {time:.6e} s), above the smallest grain radius {:.4e} m; it can pass through grains: reduce dt",
                    self.r_min
                ),
            });
        }
        Ok(())
    }

    /// Rebuilds the candidates if the particles were re-sorted
    /// (`particles_rebuilt`) or the projectile moved more than half the skin.
    pub fn update_candidates(&mut self, p: &ParticleStore, particles_rebuilt: bool) {
        let x = self.state.body.position;
        if particles_rebuilt || (x - self.at_build).norm() > 0.5 * self.skin {
            self.rebuild_candidates(p);
        }
    }

    fn rebuild_candidates(&mut self, p: &ParticleStore) {
        let saved = self.state.history();
        // The slots index the old candidates: none may be read against the new.
        self.slots.clear();
        let x = self.state.body.position;
        let reach = self.shape.bounding_radius() + 1.5 * self.skin;
        let mut cands: Vec<Candidate> = (0..p.len())
            .into_par_iter()
            .with_min_len(4096)
            .filter(|&i| {
                let r = reach + p.radius[i];
                p.active[i] && (p.position[i] - x).norm_squared() < r * r
            })
            .map(|i| Candidate {
                index: i as u32,
                id: p.id[i],
                hist_t: V3::zeros(),
                hist_r: V3::zeros(),
                hist_m: V3::zeros(),
                hist_n: 0.0,
            })
            .collect();
        if !saved.is_empty() {
            for c in &mut cands {
                if let Ok(k) = saved.binary_search_by_key(&c.id, |e| e.0) {
                    c.hist_t = saved[k].1;
                    c.hist_r = saved[k].2;
                    c.hist_m = saved[k].3;
                    c.hist_n = saved[k].4;
                }
            }
        }
        self.state.candidates = cands;
        self.at_build = x;
    }

    /// Contacts of this step, evaluated in parallel into one slot per
    /// candidate, then summed in ascending internal index into the reaction
    /// `F_p`, `T_p` and the contact stats. The forces on the particles are
    /// added by [`Self::add_to_particles`], block by block.
    /// `opening_only`: the first step after assembly (see
    /// [`crate::contact::rolling::last_spin`]).
    pub fn compute(&mut self, p: &ParticleStore, dt: f64, opening_only: bool) {
        let mut kin =
            ProjectileKinematics::from_body(&self.state.body, &self.shape, self.predicted);
        kin.opening_only = opening_only;
        let n = self.state.candidates.len();
        self.slots.clear();
        self.slots.resize(n, Slot::default());
        for c in &self.classes {
            c.compute(
                &self.shape,
                &kin,
                p,
                &mut self.state.candidates,
                &mut self.slots,
                dt,
            );
        }
        let (mut f, mut t) = (V3::zeros(), V3::zeros());
        let mut own = ContactStats::default();
        for (c, s) in self.state.candidates.iter().zip(&self.slots) {
            let Some(k) = &s.contact else {
                continue;
            };
            let i = c.index as usize;
            own.merge(&s.stats);
            f += k.reaction_force;
            t += k.reaction_torque;
            let ratio = k.overlap / p.radius[i];
            if ratio > own.max_overlap {
                own.max_overlap = ratio;
                own.max_overlap_particle = i;
            }
        }
        self.stats = own;
        self.state.force = f;
        self.state.torque = t;
    }

    /// Adds this step's contact forces (and torques, where a law makes
    /// them) onto the particles `first..first + force.len()` (internal
    /// order), in ascending index: call once per block after its gather.
    pub fn add_to_particles(&self, first: usize, force: &mut [V3], torque: &mut [V3]) {
        let c = &self.state.candidates;
        let lo = c.partition_point(|c| (c.index as usize) < first);
        let hi = c.partition_point(|c| (c.index as usize) < first + force.len());
        for (c, s) in c[lo..hi].iter().zip(&self.slots[lo..hi]) {
            if let Some(k) = &s.contact {
                let l = c.index as usize - first;
                force[l] += k.force;
                if self.torque_on_particles {
                    torque[l] += k.torque;
                }
            }
        }
    }

    /// Raises `f_max[i]` to the magnitude of this step's contact force on
    /// each particle i touching the projectile (internal order).
    pub fn max_contact_force(&self, f_max: &mut [f64]) {
        for (c, s) in self.state.candidates.iter().zip(&self.slots) {
            if let Some(k) = &s.contact {
                let i = c.index as usize;
                f_max[i] = f_max[i].max(k.force.norm());
            }
        }
    }

    /// This step's contact force on internal particle `i` from the
    /// projectile, with its magnitude, if they touch.
    pub fn contact_force(&self, i: usize) -> Option<(f64, V3)> {
        let c = &self.state.candidates;
        let k = c.partition_point(|c| (c.index as usize) < i);
        if c.get(k)?.index as usize != i {
            return None;
        }
        let f = self.slots.get(k)?.contact.as_ref()?.force;
        Some((f.norm(), f))
    }

    /// The projectile's contacts with the `marked` particles at the current
    /// state: their forces and torques times `acc.sign` into `acc`, and their
    /// stored spring energy (see `ProjectileClass::marked_contacts`).
    pub fn marked_contacts(
        &self,
        p: &ParticleStore,
        marked: &[bool],
        acc: &mut MarkedReactions,
    ) -> (f64, ContactStats) {
        let kin = ProjectileKinematics::from_body(&self.state.body, &self.shape, self.predicted);
        let (mut e, mut step) = (0.0, ContactStats::default());
        for c in &self.classes {
            let (ce, cs) =
                c.marked_contacts(&self.shape, &kin, p, &self.state.candidates, marked, acc);
            e += ce;
            step.merge(&cs);
        }
        (e, step)
    }

    /// Adds `force` and `torque` to this step's contact reaction on the
    /// projectile (the next opening kick uses it).
    pub fn correct_reaction(&mut self, force: V3, torque: V3) {
        self.state.force += force;
        self.state.torque += torque;
    }

    /// The contact stats of this step's projectile contacts (merge them into
    /// the step's stats; `max_overlap_particle` is an internal index).
    pub fn stats(&self) -> &ContactStats {
        &self.stats
    }

    /// Appends a trajectory sample if `time` has reached the next sampling
    /// time (to within 1e-9 of the interval, against rounding in `step · dt`).
    pub fn record(&mut self, time: f64) {
        let b = &self.state.body;
        self.track
            .record(time, b.position, b.velocity, self.state.force);
    }

    /// Sets the sampling interval of the trajectory \[s\] (0: every step);
    /// the next sample is taken at the next multiple of it after `time`.
    pub fn set_interval(&mut self, interval: f64, time: f64) {
        self.track.set_interval(interval, time);
    }

    /// The trajectory record so far.
    pub fn samples(&self) -> &[ProjectileSample] {
        self.track.samples()
    }

    /// Penetration measures of the record (with the current state appended
    /// when it is newer) against `surface`; `None` when they cannot be taken
    /// (no line of flight: the projectile started at rest; bad normal).
    pub fn measures(&self, surface: &SurfacePlane, time: f64) -> Option<PenetrationMeasures> {
        let b = &self.state.body;
        let extent = |d: &V3, nn: &V3| ProjectileExtent {
            lead: self
                .shape
                .support(&self.initial_orientation.inverse_transform_vector(d)),
            reach: self
                .shape
                .support(&b.orientation.inverse_transform_vector(&-nn)),
        };
        self.track
            .measures(surface, time, b.position, b.velocity, self.diameter, extent)
    }

    /// The first wall face the body's surface reaches (gap of the centre
    /// below the body's extent towards the face), with the penetration
    /// \[m\]: the rigid projectile does not contact walls (module doc).
    pub fn wall_reached(&self, faces: &[WallFace]) -> Option<(usize, f64)> {
        let b = &self.state.body;
        faces.iter().enumerate().find_map(|(k, f)| {
            let (gap, n) = f.gap(&b.position);
            let reach = self
                .shape
                .support(&b.orientation.inverse_transform_vector(&-n));
            (gap < reach).then_some((k, reach - gap))
        })
    }

    /// The state (body, last forces, histories).
    pub fn state(&self) -> &ProjectileState {
        &self.state
    }

    /// The shape.
    pub fn shape(&self) -> &Shape {
        &self.shape
    }

    /// Kinetic energy, translation + rotation \[J\].
    pub fn kinetic_energy(&self) -> f64 {
        let (k, r) = self.state.body.kinetic_energy();
        k + r
    }

    /// Work of gravity on the projectile since t = 0, `m_p g·(x_p − x_p0)` \[J\].
    pub fn gravity_work(&self, g: &V3) -> f64 {
        let b = &self.state.body;
        b.mass * g.dot(&(b.position - self.initial_position))
    }
}
