//! `Simulation`: assembles what a scene needs, then runs the time loop.
//!
//! One step (see [`crate::integrate`]): kick → drift → guards on the motion →
//! neighbour rebuild if some particle moved more than half the skin →
//! contact forces (parallel, per-contact slots) → gather (fixed order) →
//! kick → energy books and guards on the contacts. Between two steps of one
//! [`Simulation::step`] call that nothing observes, the closing kick is
//! left to the next step's opening pass (the same arithmetic, one pass
//! over the particles fewer).

use crate::bed::BedReport;
use crate::contact::column::Column;
use crate::contact::history;
use crate::contact::kernel::{make_class, ContactClass, KernelState};
use crate::contact::sweep::{OpenArgs, SceneArgs};
use crate::contact::{ContactStats, PassTiming, V3};
use crate::crushing::Crushing;
use crate::energy::{self, EnergyBooks, EnergyReport};
use crate::guards::{At, Guards};
use crate::integrate::{kick, kick_block, kick_drift, OpenReport};
use crate::materials::{LawClass, MaterialTable};
use crate::neighbors::cell_list::CellList;
use crate::neighbors::exclusion::Exclusions;
use crate::neighbors::filter::{self, Candidates};
use crate::neighbors::verlet::{self, RebuildInput};
use crate::neighbors::BLOCK;
use crate::particles::ParticleStore;
use crate::projectile::coupling::MarkedReactions;
use crate::projectile::deformable::DeformableProjectile;
use crate::projectile::{
    PenetrationMeasures, ProjectileCoupling, ProjectileSample, ProjectileState, SurfacePlane,
};
use crate::scene::{read_particle_csv, Scene};
use crate::timestep::{self, TimeStep};
use crate::walls::Walls;
use crate::EngineError;
use rayon::prelude::*;
use std::path::Path;
use std::sync::Arc;

mod checkpoint;

/// How often (in steps) the energy-growth guard evaluates the balance.
const ENERGY_CHECK_EVERY: u64 = 16;
/// The hourglass-share warning looks only at an FE body whose internal
/// energy exceeds this fraction of its kinetic energy (it deforms).
const HOURGLASS_SHARE_FLOOR: f64 = 1e-6;

/// The kernel's slots: the rebuild's candidates within this share of the
/// skin of touching ([`filter`]), re-chosen once the particles may have
/// moved half of it. Bench bed (settled, 50,000 grains): 38 % of the
/// skin's candidates do not touch; a skin of 0.05 instead of 0.2 radii ran
/// 11 % faster there but 8 % slower shaken (rebuilds), see README.
const FILTER_SHARE: f64 = 0.25;

/// A running DEM simulation.
pub struct Simulation {
    pool: Arc<rayon::ThreadPool>,
    particles: ParticleStore,
    table: MaterialTable,
    walls: Walls,
    classes: Vec<Box<dyn ContactClass>>,
    class_of: Vec<u32>,
    rotation: bool,
    gravity: V3,
    time_step: TimeStep,
    skin: f64,
    at_rebuild: Vec<V3>,
    /// Per class: the last rebuild's candidates ([`filter`]).
    candidates: Vec<Candidates>,
    /// Sum of the largest step displacements since the last filter \[m\]:
    /// no particle has moved farther.
    since_filter: f64,
    step: u64,
    time: f64,
    duration: f64,
    books: EnergyBooks,
    guards: Guards,
    stats: ContactStats,
    rebuilds: u64,
    removed: usize,
    /// Grain crushing rules (none: no `[[crushing]]`).
    crushing: Option<Crushing>,
    projectile: Option<ProjectileCoupling>,
    deformable: Option<DeformableProjectile>,
    bed_report: Option<BedReport>,
    /// Scene fingerprint of the checkpoints ([`crate::checkpoint::fingerprint`]).
    fingerprint: [u8; 32],
    /// The last step's closing half-kick of the particles is not applied
    /// yet: the next opening pass does it ([`kick_drift`]), or
    /// [`Self::settle`]. Never true between two [`Self::step`] calls.
    close_pending: bool,
    /// This step's opening (kick and drift), done already by the last
    /// step's fused pass ([`ContactClass::compute_open`]): its report.
    /// Never set between two [`Self::step`] calls.
    opened: Option<OpenReport>,
    /// The step whose positions `stats` (the largest overlap) describe.
    stats_step: Option<u64>,
    /// The smallest radius of an active particle at the last rebuild \[m\].
    r_min: f64,
    /// Steps whose closing kick and next opening ran in the contact pass.
    fused: u64,
}

impl Simulation {
    /// Assembles a simulation; `base_dir` resolves `[[particle_files]]` paths.
    pub fn new(scene: &Scene, base_dir: &Path) -> Result<Self, EngineError> {
        scene.validate()?;
        let input_scene = scene;
        // A `[bed]` becomes particles and walls (read or generated once).
        let expanded = crate::bed::expand(scene, base_dir)?;
        let (scene, bed_report) = match &expanded {
            Some((s, r)) => (s, Some(r.clone())),
            None => (scene, None),
        };
        let table = MaterialTable::from_scene(scene)?;
        let mut particles = ParticleStore::default();
        let material = |name: &str| {
            table
                .index(name)
                .ok_or_else(|| EngineError::Assembly(format!("unknown material \"{name}\"")))
        };
        for p in &scene.particles {
            let m = material(&p.material)?;
            let rho = table.materials[m].density;
            particles.push(
                p.position,
                p.velocity,
                p.angular_velocity,
                p.radius,
                rho,
                m as u32,
            );
        }
        for f in &scene.particle_files {
            let m = material(&f.material)?;
            let rho = table.materials[m].density;
            for p in read_particle_csv(&base_dir.join(&f.path))? {
                particles.push(p.position, p.velocity, [0.0; 3], p.radius, rho, m as u32);
            }
        }
        if particles.len() >= u32::MAX as usize {
            return Err(EngineError::Assembly("too many particles (≥ 2³²)".into()));
        }
        let fingerprint = crate::checkpoint::fingerprint(input_scene, &particles);
        let walls = Walls::from_specs(&scene.walls, &table)?;
        let (classes, class_of) = assemble_classes(&table);
        let sim = &scene.simulation;
        let r_max = particles.radius.iter().fold(0.0f64, |a, &b| a.max(b));
        let deformable = match &scene.projectile {
            Some(spec) if spec.kind == crate::projectile::ProjectileKind::Deformable => {
                let mut d =
                    DeformableProjectile::new(spec, &scene.materials, &table, &walls, base_dir)?;
                d.trajectory_mut().set_interval(sim.duration / 2000.0, 0.0);
                if !particles.is_empty() {
                    let m = material(&spec.material)?;
                    d.couple(&table, m, sim.skin * r_max);
                }
                Some(d)
            }
            _ => None,
        };
        let projectile = match &scene.projectile {
            Some(_) if deformable.is_some() => None,
            Some(spec) => Some(ProjectileCoupling::new(
                spec,
                &table,
                &particles,
                sim.skin * r_max,
                sim.duration,
            )?),
            None => None,
        };
        let rotation = classes.iter().any(|c| c.layout().torque)
            || projectile.as_ref().is_some_and(|p| p.makes_torque())
            || deformable
                .as_ref()
                .and_then(|d| d.coupling())
                .is_some_and(|c| c.makes_torque());
        // Projectile contact times count with the contact fraction; an FE
        // element's Courant step is itself a stable step.
        let crushing = Crushing::new(&scene.crushing, &table, &particles);
        // The step must hold for the smallest fragment a split may make.
        let sized = crushing
            .as_ref()
            .and_then(|c| c.with_smallest_fragments(&particles, &table));
        let dt_particles = sized.as_ref().map_or(&particles, |(p, _)| p);
        let mut extra: Vec<(f64, f64, String)> = projectile
            .as_ref()
            .map_or(Vec::new(), |p| p.time_step_limits(dt_particles, &table))
            .into_iter()
            .map(|(t, why)| (t, timestep::CONTACT_STABLE_FRACTION, why))
            .collect();
        extra.extend(
            deformable
                .as_ref()
                .map(|d| d.time_step_limit())
                .map(|(t, why)| (t, 1.0, why)),
        );
        if let (Some(d), Some(spec)) = (&deformable, &scene.projectile) {
            if d.coupling().is_some() {
                let m = material(&spec.material)?;
                let vmax = particles
                    .velocity
                    .iter()
                    .fold(0.0f64, |a, v| a.max(v.norm()));
                let v = d
                    .body()
                    .velocities()
                    .iter()
                    .fold(0.0f64, |a, v| a.max(v.norm()))
                    + vmax;
                let limits = d.contact_time_limits(dt_particles, &table, m, v);
                extra.extend(
                    limits
                        .into_iter()
                        .map(|(t, why)| (t, timestep::CONTACT_STABLE_FRACTION, why)),
                );
            }
        }
        let v_projectile = projectile
            .as_ref()
            .map_or(0.0, |p| p.state().body.velocity.norm());
        let reach = timestep::speed_reach(dt_particles, sim.gravity, v_projectile);
        let overlap_cap = sim.guards.overlap_abort;
        let stiff = projectile.as_ref().map_or(Vec::new(), |p| {
            p.stiff_contacts(dt_particles, &table, overlap_cap)
        });
        let chosen = timestep::choose_with(
            sim.dt,
            sim.dt_safety,
            dt_particles,
            &table,
            &walls,
            &extra,
            reach,
            &stiff,
            overlap_cap,
        );
        let time_step = with_fragment_note(chosen, sized.as_ref().map(|(_, why)| why.as_str()))?;
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(sim.threads)
            .build()
            .map_err(|e| EngineError::Assembly(format!("cannot start the thread pool: {e}")))?;
        let mut s = Self {
            pool: Arc::new(pool),
            particles,
            table,
            walls,
            classes,
            class_of,
            rotation,
            gravity: V3::from(sim.gravity),
            time_step,
            skin: sim.skin * r_max,
            at_rebuild: Vec::new(),
            candidates: Vec::new(),
            since_filter: 0.0,
            step: 0,
            time: 0.0,
            duration: sim.duration,
            books: EnergyBooks::default(),
            guards: Guards::new(sim.guards.clone()),
            stats: ContactStats::default(),
            rebuilds: 0,
            removed: 0,
            crushing,
            projectile,
            deformable,
            bed_report,
            fingerprint,
            close_pending: false,
            opened: None,
            stats_step: None,
            r_min: 0.0,
            fused: 0,
        };
        if let Some(w) = s.time_step.warning.clone() {
            s.guards.note("time step", w);
        }
        if let Some(w) = split_step_warning(scene) {
            s.guards.note("split step", w);
        }
        let pool = s.pool.clone();
        pool.install(|| {
            s.rebuild();
            s.compute_forces(None, true);
        });
        s.stats_step = Some(0);
        s.books.elastic = s.stats.elastic;
        let (k, r) = pool.install(|| energy::kinetic(&s.particles));
        let k_p = s.projectile.as_ref().map_or(0.0, |p| p.kinetic_energy())
            + s.deformable
                .as_ref()
                .map_or(0.0, |d| d.body().kinetic_energy());
        s.books.initial = k + r + k_p + s.stats.elastic;
        Ok(s)
    }

    /// Advances `n` steps; stops at the first guard abort (state of that step kept).
    pub fn step(&mut self, n: u64) -> Result<(), EngineError> {
        let pool = self.pool.clone();
        pool.install(|| {
            let mut done = Ok(());
            for k in 0..n {
                done = self.step_once(k + 1 == n);
                if done.is_err() {
                    break;
                }
            }
            // A guard abort after a deferred closing kick: the state of
            // that step is kept, kicked.
            self.settle();
            // No guard aborts after a fused pass ([`Self::opens_in_pass`]).
            debug_assert!(self.opened.is_none(), "a step's opening left over");
            done
        })
    }

    /// Applies a closing half-kick left to the next opening pass, if any
    /// (bit for bit what the step's own closing kick would have done).
    fn settle(&mut self) {
        if std::mem::take(&mut self.close_pending) {
            let h = 0.5 * self.time_step.dt;
            // Its non-finite velocities were the abort's consequence, not news.
            let _ = kick(&mut self.particles, self.gravity, h, self.rotation);
        }
    }

    /// Runs until `simulation.duration`.
    pub fn run(&mut self) -> Result<(), EngineError> {
        let left = (self.duration - self.time) / self.time_step.dt;
        let n = (left - 1e-9).ceil().max(0.0) as u64;
        self.step(n)
    }

    fn at(&self) -> At {
        At {
            step: self.step,
            time: self.time,
        }
    }

    /// One step; the elastic energy is summed only on energy-check steps and
    /// on the `last` step of a `step(n)` call (it is a state, not a running
    /// sum: skipping it elsewhere leaves the books exact). After a guard
    /// abort the elastic book may date from up to 15 steps earlier.
    fn step_once(&mut self, last: bool) -> Result<(), EngineError> {
        let dt = self.time_step.dt;
        let (g, rot) = (self.gravity, self.rotation);
        let open = match self.opened.take() {
            Some(done) => done,
            None => {
                let close = std::mem::take(&mut self.close_pending);
                kick_drift(&mut self.particles, &self.at_rebuild, g, dt, (rot, close))
            }
        };
        let (bad_v, d) = (open.opened, open.drift);
        // Counted before any early return: a later step must still see it.
        self.since_filter += d.max_step.0;
        if let Some(i) = open.closed {
            // The last step's closing kick, done here: its step reports it.
            let id = self.particles.id[i] as usize;
            return Err(self.guards.non_finite("velocity", id, self.at()).into());
        }
        if let Some(pr) = &mut self.projectile {
            pr.kick(&g, 0.5 * dt);
        }
        self.step += 1;
        self.time = self.step as f64 * dt;
        let at = self.at();
        if let Some(i) = bad_v {
            let id = self.particles.id[i] as usize;
            return Err(self.guards.non_finite("velocity", id, at).into());
        }
        if let Some(i) = d.non_finite {
            let id = self.particles.id[i] as usize;
            return Err(self.guards.non_finite("position", id, at).into());
        }
        if let Some(fe) = &mut self.deformable {
            // Kick with the last step's internal and contact forces, walls,
            // drift, element forces; the closing kick follows the contacts.
            fe.kick(&g, 0.5 * dt);
            fe.drift(&g, dt);
            fe.update_forces(dt, at.step, at.time)?;
            let e = fe.body().energy();
            // The share means something once the body deforms: in free
            // flight the internal energy is rounding (1e-14 of the kinetic
            // energy), and so is its hourglass part.
            let deforms = e.internal > HOURGLASS_SHARE_FLOOR * fe.body().kinetic_energy();
            if self.step.is_multiple_of(ENERGY_CHECK_EVERY) && e.internal > 0.0 && deforms {
                self.guards.hourglass_share(e.hourglass / e.internal, at);
            }
        }
        if let Some(pr) = &mut self.projectile {
            pr.drift(&g, dt, at.step, at.time)?;
            if self.step.is_multiple_of(ENERGY_CHECK_EVERY) {
                if let Some((face, depth)) = pr.wall_reached(&self.walls.faces) {
                    let wall = self.walls.wall_of_face[face];
                    self.guards.projectile_through_wall(wall, depth, at);
                }
            }
        }
        let (disp, who) = d.max_step;
        if !self.particles.is_empty() {
            let id = self.particles.id[who] as usize;
            let r = self.particles.radius[who];
            self.guards.step_displacement(disp, self.skin, r, id, at)?;
        }
        let mut need_rebuild = self.remove_outside(at)?;
        need_rebuild |= d.max_since_rebuild > 0.5 * self.skin;
        // Sibling fragments apart for the first time become a contact pair.
        let siblings_released = self.release_siblings();
        if need_rebuild {
            self.rebuild();
        } else if siblings_released
            || self.since_filter > 0.5 * FILTER_SHARE * self.skin
            || self.since_filter.is_nan()
        {
            // (A NaN displacement refilters too, and resets the sum.)
            self.refilter();
        }
        if let Some(pr) = &mut self.projectile {
            pr.update_candidates(&self.particles, false);
        }
        if let Some(fe) = &mut self.deformable {
            fe.update_candidates(&self.particles, false);
        }
        let energy = last || self.step.is_multiple_of(ENERGY_CHECK_EVERY);
        // The closing kick waits for the next opening pass where nothing
        // reads the velocities in between: not on the energy checks (the
        // call's last step is one), nor where a crush or an FE body acts on
        // the particles after the contacts.
        let defer = !energy && self.crushing.is_none() && self.deformable.is_none();
        if defer && self.opens_in_pass(disp) {
            // The closing kick and the next step's opening go with the
            // contacts, block by block.
            self.opened = Some(self.compute_and_open());
            self.fused += 1;
        } else {
            let kick = (!defer).then_some((g, 0.5 * dt));
            if let Some(i) = self.compute_forces(kick, energy) {
                let id = self.particles.id[i] as usize;
                return Err(self.guards.non_finite("velocity", id, at).into());
            }
            self.close_pending = defer;
        }
        self.stats_step = Some(self.step);
        if let Some(pr) = &mut self.projectile {
            pr.kick(&g, 0.5 * dt);
            pr.record(self.time);
        }
        if let Some(fe) = &mut self.deformable {
            // The nodes' external forces are this step's contacts.
            fe.kick(&g, 0.5 * dt);
            fe.record(self.time);
            if let Some(t) = fe.coupling().and_then(|c| c.tunnelling()) {
                self.guards
                    .tunnelling(t.particle as usize, t.displacement, t.radius, at);
            }
        }
        // (A split re-sorts the particles: the id is taken before.)
        let overlap_id = self.max_overlap_particle();
        let released = self.crush();
        let s = self.stats;
        if energy {
            self.books.elastic = s.elastic - released;
        }
        self.books.damping += s.damping;
        self.books.friction += s.friction;
        self.books.rolling += s.rolling;
        if s.contacts > 0 {
            self.guards.overlap(s.max_overlap, overlap_id, at)?;
        }
        if self.step.is_multiple_of(ENERGY_CHECK_EVERY) {
            let e = self.energy_report();
            let scale = self
                .books
                .initial
                .max(e.gravity_work.abs() + e.dissipated())
                .max(e.stored());
            if scale > 0.0 {
                self.guards.energy_growth(-e.balance / scale, at)?;
            }
        }
        Ok(())
    }

    /// Crushes the grains this step's contact forces overloaded (see
    /// [`crate::crushing`]), after the closing kick: the stored energy their
    /// contacts release is booked, and their contacts' forces are
    /// re-evaluated at the new radii for the next opening kick, so that
    /// velocity Verlet sees the old potential up to this instant and the new
    /// one after it (else each crush would leave an error of order
    /// `F v dt / 2` per contact).
    ///
    /// Returns the stored energy released (the step's elastic energy, summed
    /// at the old radii, is that much too high).
    fn crush(&mut self) -> f64 {
        let Some(cr) = &mut self.crushing else {
            return 0.0;
        };
        let mut f_max = cr.take_force_buffer(self.particles.len());
        for c in &self.classes {
            c.max_contact_force(&mut f_max);
        }
        if let Some(pr) = &self.projectile {
            pr.max_contact_force(&mut f_max);
        }
        let picked = cr.select(&self.particles, f_max);
        if picked.is_empty() {
            return 0.0;
        }
        if cr.splits() {
            return self.crush_split(&picked);
        }
        let n = self.particles.len();
        let marked = marks(n, &picked);
        let (mut df, mut dt) = (vec![V3::zeros(); n], vec![V3::zeros(); n]);
        let old = self.marked_contacts(&marked, -1.0, &mut df, &mut dt);
        let spin = match &mut self.crushing {
            Some(cr) => cr.shrink(&mut self.particles, &picked),
            None => 0.0,
        };
        let new = self.marked_contacts(&marked, 1.0, &mut df, &mut dt);
        self.add_to_forces(&df, &dt);
        self.book_crush(old, new, spin)
    }

    /// Books a crush from its marked contacts before (`old`) and after
    /// (`new`) the change ([`Self::marked_contacts`]) and the spin energy
    /// lost, `spin`; corrects the projectile's reaction by their shares.
    /// Returns the stored energy released.
    fn book_crush(&mut self, old: MarkedContacts, new: MarkedContacts, spin: f64) -> f64 {
        let ((before, old_body, old_step), (after, new_body, new_step)) = (old, new);
        self.books.crushing += before - after + spin;
        // This step's books charged the old contacts' dissipation (all but
        // their normal elastic work) for a whole step centred here; they act
        // for its first half only, the new contacts for the second.
        self.books.damping += 0.5 * (new_step.damping - old_step.damping);
        if let Some(pr) = &mut self.projectile {
            pr.correct_reaction(old_body.0 + new_body.0, old_body.1 + new_body.1);
        }
        before - after
    }

    /// Adds `df` and `dt` to the particles' forces and torques.
    fn add_to_forces(&mut self, df: &[V3], dt: &[V3]) {
        let p = &mut self.particles;
        for (k, (f, t)) in df.iter().zip(dt).enumerate() {
            p.force[k] += f;
            p.torque[k] += t;
        }
    }

    /// [`Self::crush`] where grains split into fragments (new particles):
    /// the old contacts of the `picked` grains are taken off the forces,
    /// the grains split, the lists are rebuilt (the new siblings left out)
    /// and the contacts of the fragments added, found again by id.
    fn crush_split(&mut self, picked: &[usize]) -> f64 {
        let n = self.particles.len();
        let marked = marks(n, picked);
        let (mut df, mut dt) = (vec![V3::zeros(); n], vec![V3::zeros(); n]);
        let old = self.marked_contacts(&marked, -1.0, &mut df, &mut dt);
        let axes = self.loading_axes(picked);
        self.add_to_forces(&df, &dt);
        let p = &mut self.particles;
        let crushed: Vec<u32> = picked.iter().map(|&i| p.id[i]).collect();
        let spin = match &mut self.crushing {
            Some(cr) => cr.apply(p, picked, &axes),
            None => 0.0,
        };
        self.rebuild();
        // The crushed grains' ids are now their first fragments'; the
        // second fragments have the ids from `n` up.
        let p = &self.particles;
        let mut is_crushed = vec![false; n];
        for &id in &crushed {
            is_crushed[id as usize] = true;
        }
        let marked: Vec<bool> =
            p.id.iter()
                .map(|&id| id as usize >= n || is_crushed[id as usize])
                .collect();
        let m = p.len();
        let (mut df, mut dt) = (vec![V3::zeros(); m], vec![V3::zeros(); m]);
        let new = self.marked_contacts(&marked, 1.0, &mut df, &mut dt);
        self.add_to_forces(&df, &dt);
        self.book_crush(old, new, spin)
    }

    /// The unit loading axis of each `picked` grain: the direction of its
    /// largest contact force this step, with grains or the projectile
    /// ([`crate::crushing::axis`]).
    fn loading_axes(&self, picked: &[usize]) -> Vec<V3> {
        use crate::crushing::axis;
        picked
            .iter()
            .map(|&i| {
                let grains = self
                    .classes
                    .iter()
                    .filter_map(|c| axis::largest_contact(c.lists(), i));
                let body = self.projectile.as_ref().and_then(|pr| pr.contact_force(i));
                axis::unit_axis(grains.chain(body))
            })
            .collect()
    }

    /// Releases the sibling fragments now apart ([`crate::crushing::siblings`]);
    /// true if any was (the lists must be filtered again).
    fn release_siblings(&mut self) -> bool {
        match &mut self.crushing {
            Some(c) if !c.siblings().is_empty() => c.siblings_mut().prune(&self.particles),
            _ => false,
        }
    }

    /// Every contact of a `marked` particle at the current state: their
    /// forces and torques times `sign` into `force`/`torque` (the
    /// projectile's share returned), and their stored spring energy.
    fn marked_contacts(
        &self,
        marked: &[bool],
        sign: f64,
        force: &mut [V3],
        torque: &mut [V3],
    ) -> MarkedContacts {
        let p = &self.particles;
        let (n_materials, dt) = (self.table.materials.len(), self.time_step.dt);
        let st = kernel_state(p, &self.walls, n_materials, dt, true, false);
        let (mut energy, mut step) = (0.0, ContactStats::default());
        for c in &self.classes {
            let (e, s) = c.marked_contacts(&st, marked, sign, force, torque);
            energy += e;
            step.merge(&s);
        }
        let mut acc = MarkedReactions {
            sign,
            dt: self.time_step.dt,
            force,
            torque,
            body_force: V3::zeros(),
            body_torque: V3::zeros(),
        };
        if let Some(pr) = &self.projectile {
            let (e, s) = pr.marked_contacts(p, marked, &mut acc);
            energy += e;
            step.merge(&s);
        }
        (energy, (acc.body_force, acc.body_torque), step)
    }

    /// Crush events so far (0 without `[[crushing]]`).
    pub fn crush_events(&self) -> u64 {
        self.crushing.as_ref().map_or(0, |c| c.events())
    }

    /// Sibling fragment pairs that may not interact yet (still overlapping,
    /// never apart; see [`crate::crushing::siblings`]).
    pub fn sibling_pairs(&self) -> usize {
        self.crushing.as_ref().map_or(0, |c| c.siblings().len())
    }

    /// Whether the scene has crushable grains.
    pub fn crushes(&self) -> bool {
        self.crushing.is_some()
    }

    /// Removes particles outside `guards.domain`; true if any was removed.
    fn remove_outside(&mut self, at: At) -> Result<bool, EngineError> {
        let Some(dom) = self.guards.spec.domain else {
            return Ok(false);
        };
        let p = &mut self.particles;
        let mut any = false;
        for i in 0..p.len() {
            let x = p.position[i];
            if p.active[i] && (0..3).any(|a| x[a] < dom[a] || x[a] > dom[a + 3]) {
                p.active[i] = false;
                self.books.removed += 0.5 * p.mass[i] * p.velocity[i].norm_squared()
                    + 0.5 * p.angular_velocity[i].norm_squared() / p.inv_inertia[i];
                p.velocity[i] = V3::zeros();
                p.angular_velocity[i] = V3::zeros();
                self.removed += 1;
                any = true;
                let id = p.id[i] as usize;
                self.guards.left_domain(id, self.removed, p.len(), at)?;
            }
        }
        Ok(any)
    }

    /// Re-sorts particles by cell and rebuilds every class's lists, keeping history.
    fn rebuild(&mut self) {
        let saved = self.saved_history();
        let mut cells = self.cell_grid();
        let p = &mut self.particles;
        let keys = cells.keys(&p.position, &p.active);
        let order = cells.sort(&keys);
        p.permute(&order);
        if let Some(c) = self.crushing.as_mut().filter(|c| c.splits()) {
            c.siblings_mut().reindex(&self.particles.id);
        }
        self.build_lists(&cells, &saved);
        self.refilter();
        self.at_rebuild.clone_from(&self.particles.position);
        self.r_min = self.particles.smallest_radius();
        self.rebuilds += 1;
        if let Some(pr) = &mut self.projectile {
            pr.update_candidates(&self.particles, true);
        }
        if let Some(fe) = &mut self.deformable {
            fe.update_candidates(&self.particles, true);
        }
    }

    /// Every class's contact history, keyed by pair (survives a re-sort).
    fn saved_history(&self) -> Vec<history::SavedHistory> {
        self.classes
            .iter()
            .map(|c| history::save(c.lists(), &self.particles.id))
            .collect()
    }

    /// The cell grid over the active particles at their current positions
    /// (not yet sorted).
    fn cell_grid(&self) -> CellList {
        let p = &self.particles;
        let r_max = p.active_radii().fold(0.0f64, f64::max);
        CellList::new(&p.position, &p.active, 2.0 * r_max + self.skin)
    }

    /// Builds every class's lists at the current positions (particles in
    /// the cell order of `cells`) and puts the `saved` history back.
    fn build_lists(&mut self, cells: &CellList, saved: &[history::SavedHistory]) {
        let p = &self.particles;
        let layouts: Vec<_> = self.classes.iter().map(|c| c.layout()).collect();
        let input = RebuildInput {
            position: &p.position,
            radius: &p.radius,
            material: &p.material,
            active: &p.active,
            faces: &self.walls.faces,
            face_material: &self.walls.material,
            n_materials: self.table.materials.len(),
            class_of: &self.class_of,
            skin: self.skin,
            cells,
        };
        let lists = verlet::rebuild(&input, &layouts);
        self.candidates.clear();
        for ((c, mut l), saved) in self.classes.iter_mut().zip(lists).zip(saved) {
            history::restore(&mut l, &p.id, saved);
            self.candidates.push(Candidates::of(&l));
            c.set_lists(l);
        }
    }

    /// Re-chooses every class's slots from the last rebuild's candidates at
    /// the current positions and radii ([`filter`]; bit-identical results).
    /// Also due after [`Self::build_lists`] once the positions are current.
    /// Sibling fragments that still overlap are left out ([`Exclusions`]).
    fn refilter(&mut self) {
        let p = &self.particles;
        let margin = FILTER_SHARE * self.skin;
        let exclude = self
            .crushing
            .as_ref()
            .map_or_else(Exclusions::default, |c| c.siblings().exclusions(p.len()));
        for (c, all) in self.classes.iter_mut().zip(&self.candidates) {
            let l = filter::refilter(c.lists(), all, (&p.position, &p.radius), margin, &exclude);
            c.set_lists(l);
        }
        self.since_filter = 0.0;
    }

    /// Whether this step's contacts may run fused with the closing kick and
    /// the next step's opening ([`Self::compute_and_open`]), the step's
    /// largest displacement being `disp`: where one law class makes every
    /// force (and torque), and where no guard can abort after the contacts
    /// (that would leave the state a drift too far). The overlap guard is the
    /// one that could: the largest overlap ratio grows per step by at most
    /// `2 disp / r_min` (each centre moved at most `disp`), so the last
    /// step's ratio plus that must stay below the abort level.
    fn opens_in_pass(&self, disp: f64) -> bool {
        let one_class = match &self.classes[..] {
            [c] => !self.rotation || c.layout().torque,
            _ => false,
        };
        let bound = self.stats.max_overlap + 2.0 * disp / self.r_min;
        one_class
            && self.projectile.is_none()
            && self.stats_step == Some(self.step - 1)
            && bound * (1.0 + 1e-9) < self.guards.spec.overlap_abort
    }

    /// This step's contact forces fused with its closing kick and the next
    /// step's opening kick and drift, block by block
    /// ([`ContactClass::compute_open`]); returns the opening's report.
    fn compute_and_open(&mut self) -> OpenReport {
        let scene = SceneArgs {
            faces: &self.walls.faces,
            face_material: &self.walls.material,
            n_materials: self.table.materials.len(),
            dt: self.time_step.dt,
            first: self.step == 1,
        };
        let open = OpenArgs {
            at_rebuild: &self.at_rebuild,
            gravity: self.gravity,
            rotation: self.rotation,
        };
        let chunks = rayon::current_num_threads();
        let report = self.classes[0].compute_open(&mut self.particles, scene, open, chunks);
        self.stats = class_stats(&self.classes);
        report
    }

    /// Contact forces of the current positions, then (with `kick = Some((g, h))`)
    /// the closing kick by `h`, fused with the gather block by block: each
    /// block's forces are complete once its partner shares are in. Returns
    /// the first internal particle whose velocity is not finite.
    /// With `energy` false, `stats.elastic` is left incomplete.
    fn compute_forces(&mut self, kick: Option<(V3, f64)>, energy: bool) -> Option<usize> {
        let rotation = self.rotation;
        let p = &mut self.particles;
        if self.classes.is_empty() {
            p.force.par_iter_mut().for_each(|f| *f = V3::zeros());
        }
        {
            // The kernel reads the state and writes the sums: force and
            // torque are moved out for the evaluation, then back.
            let (mut force, mut torque) =
                (std::mem::take(&mut p.force), std::mem::take(&mut p.torque));
            let (n_materials, dt) = (self.table.materials.len(), self.time_step.dt);
            let mut st = kernel_state(p, &self.walls, n_materials, dt, energy, self.step == 1);
            st.records = self.crushing.is_some();
            // The first class writes the sums (no zeroing pass), later ones add;
            // likewise for the torque and the first class that makes torque.
            let mut torque_written = false;
            if let [c] = &mut self.classes[..] {
                // One class: its gather is fused with its compute (a range of
                // blocks per thread).
                let makes_torque = c.layout().torque;
                let chunks = rayon::current_num_threads();
                c.compute_fused(&st, &mut force, &mut torque, makes_torque, chunks);
                torque_written = makes_torque;
            } else {
                for (k, c) in self.classes.iter_mut().enumerate() {
                    let makes_torque = c.layout().torque;
                    c.compute(
                        &st,
                        &mut force,
                        &mut torque,
                        k == 0,
                        makes_torque && !torque_written,
                    );
                    torque_written |= makes_torque;
                }
            }
            // Only the projectile's laws make torque: nothing wrote it yet.
            if rotation && !torque_written {
                torque.par_iter_mut().for_each(|t| *t = V3::zeros());
            }
            (p.force, p.torque) = (force, torque);
        }
        if let Some(pr) = &mut self.projectile {
            pr.compute(p, self.time_step.dt, self.step == 1);
        }
        if let Some(fe) = &mut self.deformable {
            fe.compute_contacts(p, &self.gravity, self.time_step.dt, self.step == 1);
        }
        let projectile = self.projectile.as_ref();
        let surface = self.deformable.as_ref().and_then(|d| d.coupling());
        let classes = &self.classes;
        let bad = (
            p.force.par_chunks_mut(BLOCK),
            p.torque.par_chunks_mut(BLOCK),
            p.velocity.par_chunks_mut(BLOCK),
            p.angular_velocity.par_chunks_mut(BLOCK),
            p.inv_mass.par_chunks(BLOCK),
            p.inv_inertia.par_chunks(BLOCK),
            p.active.par_chunks(BLOCK),
        )
            .into_par_iter()
            .enumerate()
            .filter_map(|(b, (f, t, v, w, im, ii, a))| {
                for c in classes {
                    c.gather_block(b, f, t);
                }
                if let Some(pr) = projectile {
                    pr.add_to_particles(b * BLOCK, f, t);
                }
                if let Some(c) = surface {
                    c.add_to_particles(b * BLOCK, f, t);
                }
                let (g, h) = kick?;
                kick_block(v, w, f, t, im, ii, a, g, h, rotation).map(|l| b * BLOCK + l)
            })
            .min();
        let mut stats = class_stats(&self.classes);
        if let Some(pr) = &self.projectile {
            stats.merge(pr.stats());
        }
        if let Some(c) = surface {
            stats.merge(c.stats());
        }
        self.stats = stats;
        bad
    }

    /// Steps so far whose closing kick and the next step's opening ran in
    /// the contact pass, block by block ([`ContactClass::compute_open`]).
    pub fn fused_steps(&self) -> u64 {
        self.fused
    }

    /// Simulated time \[s\].
    pub fn time(&self) -> f64 {
        self.time
    }
    /// Time step \[s\].
    pub fn dt(&self) -> f64 {
        self.time_step.dt
    }
    /// Why the time step is what it is.
    pub fn dt_reason(&self) -> String {
        self.time_step.reason.clone()
    }
    /// The stiffest contact state the scene can reach and what it is
    /// ([`crate::timestep::stiff`]); `None` without Hertz pairs in motion.
    pub fn stiffest_contact(&self) -> Option<&(timestep::stiff::StiffContact, String)> {
        self.time_step.stiffest.as_ref()
    }
    /// The stable limit of the time step \[s\] and what sets it.
    pub fn dt_limit(&self) -> (f64, String) {
        (self.time_step.limit, self.time_step.limit_reason.clone())
    }
    /// Steps taken.
    pub fn step_count(&self) -> u64 {
        self.step
    }
    /// `simulation.duration` \[s\].
    pub fn duration(&self) -> f64 {
        self.duration
    }
    /// Number of particles (removed ones included).
    pub fn particle_count(&self) -> usize {
        self.particles.len()
    }
    /// Centres in input order \[m\].
    pub fn positions(&self) -> Vec<[f64; 3]> {
        self.input_order3(&self.particles.position)
    }
    /// Velocities in input order \[m/s\].
    pub fn velocities(&self) -> Vec<[f64; 3]> {
        self.input_order3(&self.particles.velocity)
    }
    /// Angular velocities in input order \[rad/s\].
    pub fn angular_velocities(&self) -> Vec<[f64; 3]> {
        self.input_order3(&self.particles.angular_velocity)
    }
    /// Radii in input order \[m\].
    pub fn radii(&self) -> Vec<f64> {
        self.particles.to_input_order(&self.particles.radius)
    }
    /// Masses in input order \[kg\].
    pub fn masses(&self) -> Vec<f64> {
        self.particles.to_input_order(&self.particles.mass)
    }
    fn input_order3(&self, v: &[V3]) -> Vec<[f64; 3]> {
        let a: Vec<[f64; 3]> = v.iter().map(|x| [x.x, x.y, x.z]).collect();
        self.particles.to_input_order(&a)
    }
    /// Energies and books \[J\].
    pub fn energy(&self) -> EnergyReport {
        self.pool.install(|| self.energy_report())
    }
    fn energy_report(&self) -> EnergyReport {
        let mut e = energy::report(&self.particles, self.gravity, &self.books);
        if let Some(p) = &self.projectile {
            e.add_body(p.kinetic_energy(), p.gravity_work(&self.gravity));
        }
        if let Some(d) = &self.deformable {
            let b = d.body();
            e.add_fe(b.kinetic_energy(), &b.energy());
        }
        e
    }
    /// The deformable projectile, if the scene has one.
    pub fn deformable(&self) -> Option<&DeformableProjectile> {
        self.deformable.as_ref()
    }
    /// Node positions of a deformable projectile \[m\].
    pub fn projectile_nodes(&self) -> Option<Vec<[f64; 3]>> {
        let d = self.deformable.as_ref()?;
        Some(d.body().positions().iter().map(|x| (*x).into()).collect())
    }
    /// Node velocities of a deformable projectile \[m/s\].
    pub fn projectile_node_velocities(&self) -> Option<Vec<[f64; 3]>> {
        let d = self.deformable.as_ref()?;
        Some(d.body().velocities().iter().map(|x| (*x).into()).collect())
    }
    /// Effective plastic strain per element of a deformable projectile.
    pub fn projectile_plastic_strain(&self) -> Option<Vec<f64>> {
        Some(self.deformable.as_ref()?.body().plastic_strain().to_vec())
    }
    /// Projectile centre of mass \[m\], if the scene has a projectile.
    pub fn projectile_position(&self) -> Option<[f64; 3]> {
        let fe = || {
            self.deformable
                .as_ref()
                .map(|d| d.body().centre_of_mass().into())
        };
        self.projectile
            .as_ref()
            .map(|p| p.state().body.position.into())
            .or_else(fe)
    }
    /// Projectile velocity \[m/s\].
    pub fn projectile_velocity(&self) -> Option<[f64; 3]> {
        let fe = || {
            let d = self.deformable.as_ref()?;
            Some(d.body().centre_of_mass_velocity().into())
        };
        self.projectile
            .as_ref()
            .map(|p| p.state().body.velocity.into())
            .or_else(fe)
    }
    /// Projectile angular velocity, world frame \[rad/s\].
    pub fn projectile_angular_velocity(&self) -> Option<[f64; 3]> {
        let w = |p: &ProjectileCoupling| p.state().body.angular_velocity().into();
        self.projectile.as_ref().map(w)
    }
    /// Projectile orientation (body → world) as a unit quaternion `[w, x, y, z]`.
    pub fn projectile_orientation(&self) -> Option<[f64; 4]> {
        self.projectile.as_ref().map(|p| {
            let q = p.state().body.orientation;
            [q.w, q.i, q.j, q.k]
        })
    }
    /// Contact force on the projectile of the last step \[N\] (gravity excluded).
    pub fn projectile_force(&self) -> Option<[f64; 3]> {
        let fe = || Some(self.deformable.as_ref()?.contact_force().into());
        self.projectile
            .as_ref()
            .map(|p| p.state().force.into())
            .or_else(fe)
    }
    /// Contact torque on the projectile about its centre of mass, last step \[N·m\].
    pub fn projectile_torque(&self) -> Option<[f64; 3]> {
        self.projectile.as_ref().map(|p| p.state().torque.into())
    }
    /// The projectile's mass \[kg\] (a deformable one: its nodes' total).
    pub fn projectile_mass(&self) -> Option<f64> {
        match (&self.projectile, &self.deformable) {
            (Some(p), _) => Some(p.state().body.mass),
            (None, Some(d)) => Some(d.body().total_mass()),
            (None, None) => None,
        }
    }
    /// The projectile's state (body, last forces, contact histories).
    pub fn projectile_state(&self) -> Option<&ProjectileState> {
        self.projectile.as_ref().map(|p| p.state())
    }
    /// The projectile's trajectory record (t = 0 first), empty without one.
    pub fn projectile_trajectory(&self) -> &[ProjectileSample] {
        match (&self.projectile, &self.deformable) {
            (Some(p), _) => p.samples(),
            (None, Some(d)) => d.trajectory().samples(),
            (None, None) => &[],
        }
    }
    /// Samples the trajectory every `dt_s` simulated seconds from now on
    /// (0: every step; default duration / 2000).
    pub fn set_trajectory_interval(&mut self, dt_s: f64) -> Result<(), EngineError> {
        if !(dt_s.is_finite() && dt_s >= 0.0) {
            return Err(EngineError::Assembly(format!(
                "trajectory interval {dt_s} s is not valid; expected a finite number ≥ 0"
            )));
        }
        if let Some(p) = &mut self.projectile {
            p.set_interval(dt_s, self.time);
        }
        if let Some(d) = &mut self.deformable {
            d.trajectory_mut().set_interval(dt_s, self.time);
        }
        Ok(())
    }
    /// Penetration measures of the trajectory so far against the soil
    /// surface (see [`crate::projectile::measures`]); `None` without a
    /// projectile or when no line of flight exists (it started at rest).
    pub fn penetration_measures(&self, surface: &SurfacePlane) -> Option<PenetrationMeasures> {
        match (&self.projectile, &self.deformable) {
            (Some(p), _) => p.measures(surface, self.time),
            (None, Some(d)) => d.measures(surface, self.time),
            (None, None) => None,
        }
    }
    /// How the scene's `[bed]` was made (density, profile, settling), if it has one.
    pub fn bed_report(&self) -> Option<&BedReport> {
        self.bed_report.as_ref()
    }
    /// Touching contacts (particle–particle, particle–wall, particle–projectile) of the last step.
    pub fn contact_count(&self) -> usize {
        self.stats.contacts
    }
    /// Largest overlap / smaller radius of the last step.
    pub fn max_overlap_ratio(&self) -> f64 {
        self.stats.max_overlap
    }
    /// The particle (input index) of [`Self::max_overlap_ratio`]: of equal
    /// ratios, the first met in the kernels' fixed order (0 without contacts).
    pub fn max_overlap_particle(&self) -> usize {
        let at = self.particles.id.get(self.stats.max_overlap_particle);
        at.map_or(0, |&id| id as usize)
    }
    /// Deduplicated guard warnings.
    pub fn warnings(&self) -> &[String] {
        self.guards.warnings()
    }
    /// Where the contact passes on more than one thread spent their time
    /// since assembly (busiest and mean thread, waiting, the openings
    /// after the passes; all zero on one thread): the thread scaling's
    /// losses, as `bench_bed` reports them.
    pub fn pass_timing(&self) -> PassTiming {
        self.classes
            .iter()
            .fold(PassTiming::default(), |t, c| t.merged(c.pass_timing()))
    }
    /// Worker threads of the pool.
    pub fn threads(&self) -> usize {
        self.pool.current_num_threads()
    }
    /// Neighbour-list rebuilds so far (the initial build included).
    pub fn rebuild_count(&self) -> u64 {
        self.rebuilds
    }
    /// Whether rotation is integrated (some law makes torque).
    pub fn integrates_rotation(&self) -> bool {
        self.rotation
    }
    /// The law classes assembled (one monomorphised kernel each).
    pub fn law_classes(&self) -> Vec<LawClass> {
        self.classes.iter().map(|c| c.class()).collect()
    }
    /// Heap memory per particle: state, neighbour lists, slots, history \[bytes\].
    pub fn bytes_per_particle(&self) -> f64 {
        let n = self.particles.len().max(1);
        let lists: usize = self
            .classes
            .iter()
            .map(|c| c.lists().bytes())
            .sum::<usize>()
            + self.candidates.iter().map(|c| c.bytes()).sum::<usize>();
        let state = self.particles.bytes_per_particle() * self.particles.len()
            + self.at_rebuild.capacity() * std::mem::size_of::<V3>();
        (lists + state) as f64 / n as f64
    }
}

/// One kernel per distinct law class; `class_of[a*n+b]` says which a pair uses.
/// The kernel's view of the particles `p` (predicted velocities for the
/// laws, half-step ones for the spring increments) and the `walls`.
/// A warning for split crushing finer than three generations at an automatic
/// step above `dt_safety = 0.1`: the fragments of one grain stay a clump of
/// overlapping spheres, stiffer than the step's coordination assumes (the
/// Koyanagi column at `min_radius_ratio` 0.25 and 0.2 booked 3–6 % drift;
/// 0.1 closed the books, docs/koyanagi.md "Fragments as particles").
fn split_step_warning(scene: &Scene) -> Option<String> {
    let sim = &scene.simulation;
    let auto = matches!(sim.dt, crate::scene::TimeStepSpec::Auto);
    let k = scene.crushing.iter().position(|c| {
        c.fragments == crate::scene::FragmentModel::Split && c.min_radius_ratio < 0.5
    })?;
    (auto && sim.dt_safety > 0.1).then(|| {
        format!(
            "crushing[{k}]: fragments = \"split\" with min_radius_ratio = {} (< 0.5) at \
             simulation.dt_safety = {}: clumps of overlapping fragments are stiffer than \
             the automatic step assumes and the energy books may drift by percents; \
             dt_safety = 0.1 closed them in docs/koyanagi.md (\"Fragments as particles\")",
            scene.crushing[k].min_radius_ratio, sim.dt_safety
        )
    })
}

/// The chosen time step, or its refusal, with `why` (the step was sized on
/// the smallest crushing fragments) added to every reason it gives.
fn with_fragment_note(
    chosen: Result<TimeStep, EngineError>,
    why: Option<&str>,
) -> Result<TimeStep, EngineError> {
    let Some(why) = why else {
        return chosen;
    };
    match chosen {
        Ok(mut t) => {
            t.reason = format!("{}; {why}", t.reason);
            t.limit_reason = format!("{}; {why}", t.limit_reason);
            Ok(t)
        }
        Err(EngineError::TimeStepTooLarge {
            given,
            limit,
            reason,
        }) => Err(EngineError::TimeStepTooLarge {
            given,
            limit,
            reason: format!("{reason}; {why}"),
        }),
        Err(e) => Err(e),
    }
}

/// What [`Simulation::marked_contacts`] returns: the stored energy of the
/// marked particles' contacts, the projectile's share of their force and
/// torque, and one step of their books.
type MarkedContacts = (f64, (V3, V3), ContactStats);

/// `marked[i]` set for the `picked` of `n` particles.
fn marks(n: usize, picked: &[usize]) -> Vec<bool> {
    let mut marked = vec![false; n];
    for &i in picked {
        marked[i] = true;
    }
    marked
}

/// The contact stats of this step's particle contacts: every class's
/// blocks, in block order.
fn class_stats(classes: &[Box<dyn ContactClass>]) -> ContactStats {
    let mut stats = ContactStats::default();
    for c in classes {
        for b in &c.lists().blocks {
            stats.merge(&b.stats);
        }
    }
    stats
}

fn kernel_state<'a>(
    p: &'a ParticleStore,
    walls: &'a Walls,
    n_materials: usize,
    dt: f64,
    energy: bool,
    opening_only: bool,
) -> KernelState<'a> {
    let moving = [
        &p.position,
        &p.velocity,
        &p.angular_velocity,
        &p.velocity_pred,
        &p.angular_velocity_pred,
    ]
    .map(|a| Column::new(a));
    let scene = SceneArgs {
        faces: &walls.faces,
        face_material: &walls.material,
        n_materials,
        dt,
        first: opening_only,
    };
    let fixed = (
        &p.radius[..],
        &p.mass[..],
        &p.inv_inertia[..],
        &p.material[..],
    );
    KernelState::new(moving, fixed, scene, energy)
}

fn assemble_classes(table: &MaterialTable) -> (Vec<Box<dyn ContactClass>>, Vec<u32>) {
    let nm = table.materials.len();
    let mut kinds: Vec<LawClass> = Vec::new();
    for law in &table.laws {
        if !kinds.contains(&law.class) {
            kinds.push(law.class);
        }
    }
    let mut class_of = vec![u32::MAX; nm * nm];
    let mut classes = Vec::new();
    for (c, kind) in kinds.iter().enumerate() {
        let mut params = Vec::new();
        let mut param_of = vec![u32::MAX; nm * nm];
        for a in 0..nm {
            for b in 0..nm {
                if let Some(l) = table.law_of(a, b) {
                    if table.laws[l].class == *kind {
                        class_of[a * nm + b] = c as u32;
                        param_of[a * nm + b] = params.len() as u32;
                        params.push(table.laws[l].params);
                    }
                }
            }
        }
        classes.push(make_class(*kind, params, param_of));
    }
    (classes, class_of)
}
