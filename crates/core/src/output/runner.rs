//! The run driver: a [`Simulation`] run to its duration in chunks, with a
//! progress callback, time histories, snapshots and `summary.json`.
//!
//! - **Chunks**: the driver steps up to the next history row, snapshot or
//!   callback, whichever comes first; chunks are sized for about
//!   [`RunPlan::callback_every_s`] of wall time, so a progress bar moves and
//!   Ctrl-C is seen promptly. The callback returns
//!   [`ControlFlow::Break`] to stop the run (the outputs are still written).
//! - **History** (`history.csv`): a row at the start, at the first step at
//!   or after each multiple of `history_interval` (0: every step), and at
//!   the end if that is not already a row. Columns: `time`, the energy books
//!   (`kinetic`, `rotational`, `projectile_kinetic`, `elastic`, `damping`,
//!   `friction`, `rolling`, `gravity_work`, `balance`), and with a
//!   projectile its centre `projectile_x…z`, velocity `projectile_vx…vz`
//!   and contact force `projectile_fx…fz`.
//! - **Snapshots** (with `snapshot_interval > 0`): at the start, at each
//!   multiple of the interval, and at the end (the last state, also after an
//!   abort): `snapshots/particles_NNNNNN.vtp` (part 0) and, with a
//!   projectile, `snapshots/projectile_NNNNNN.vtp` (part 1: a rigid one's
//!   viewing mesh, see [`super::surface_mesh`]; a deformable one's deformed
//!   FE surface, see [`super::fe_surface`]), listed in `snapshots.pvd`. The `.pvd`
//!   and `history.csv` are rewritten after every snapshot, so a killed run
//!   leaves a consistent series.
//! - **Summary** (`summary.json`, [`super::summary`]): at the end, after an
//!   interruption, and after an abort (the error is then returned with the
//!   record).
//! - **Checkpoints** (with `checkpoint_interval > 0` and an output
//!   directory): `checkpoint/state.bin` at the first step at or after each
//!   multiple of the interval, and when the caller stops the run (see
//!   [`crate::checkpoint`]); the engine state plus these records (history
//!   rows, snapshot series, due steps). [`resume`] carries on from it and
//!   ends bit for bit where the uninterrupted run ends: chunk boundaries do
//!   not change the arithmetic of a step.
//!
//! Every file is written atomically. With no output directory nothing is
//! written and the record is only returned.

use super::fe_surface::fe_surface_vtp;
use super::formulas::FormulasPlan;
use super::run_state::{Records, DRIVER};
use super::summary::{summary_json, RunEnd, SummaryInput};
use super::surface_mesh::SurfaceMesh;
use super::vtk::{snapshot_name, write_text};
use super::{particles_vtp, prepare_output_dir, surface_vtp, History, OutputError, ParticleFrame};
use super::{write_atomic, PvdSeries};
use crate::checkpoint::{self, CheckpointError, Checkpointable, Encoder};
use crate::projectile::SurfacePlane;
use crate::scene::{ReferenceSpec, Scene};
use crate::{EngineError, Simulation};
use nalgebra::{UnitQuaternion, Vector3};
use std::ops::ControlFlow;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// What a run records and where (from the scene's `[output]`, `[surface]`,
/// `[reference]`; fields may be changed before [`run`]).
#[derive(Debug, Clone)]
pub struct RunPlan {
    /// Output directory; `None`: write nothing.
    pub out_dir: Option<PathBuf>,
    /// Simulated time between history rows \[s\] (0: every step).
    pub history_interval: f64,
    /// Simulated time between snapshots \[s\]; `None`: no snapshots.
    pub snapshot_interval: Option<f64>,
    /// Simulated time between checkpoints \[s\]; `None`: no checkpoints
    /// (written only with an output directory).
    pub checkpoint_interval: Option<f64>,
    /// The soil surface the penetration is measured from.
    pub surface: Option<SurfacePlane>,
    /// The measured result to compare with.
    pub reference: Option<ReferenceSpec>,
    /// The projectile's viewing mesh (body frame), if it has one.
    pub projectile_mesh: Option<SurfaceMesh>,
    /// Wall time between two progress callbacks \[s\] (about). Default 0.2.
    pub callback_every_s: f64,
    /// The empirical formulas set beside the depth (`[formulas]`).
    pub formulas: Option<FormulasPlan>,
}

impl RunPlan {
    /// The plan of `scene`, assembled as `sim`, writing into `out_dir`.
    pub fn new(scene: &Scene, sim: &Simulation, out_dir: Option<PathBuf>) -> Self {
        let o = &scene.output;
        Self {
            out_dir,
            history_interval: o.history_interval_or_default(scene.simulation.duration),
            snapshot_interval: o.snapshots(),
            checkpoint_interval: o.checkpoint_interval.filter(|&c| c > 0.0),
            surface: surface_of(scene, sim),
            reference: scene.reference.clone(),
            projectile_mesh: scene
                .projectile
                .as_ref()
                .filter(|p| p.kind != crate::projectile::ProjectileKind::Deformable)
                .and_then(|p| p.shape().ok())
                .map(|s| SurfaceMesh::of_shape(&s, 24, 32)),
            callback_every_s: 0.2,
            // Built (and so checked) by the scene's validation already.
            formulas: scene
                .formulas
                .as_ref()
                .zip(scene.projectile.as_ref())
                .and_then(|(f, p)| FormulasPlan::new(f, p).ok()),
        }
    }
}

/// The soil surface: `[surface]`, else the top of `[bed]` (normal +z),
/// else the plane touching the highest particle, normal against gravity
/// (+z without gravity); `None` without particles.
pub fn surface_of(scene: &Scene, sim: &Simulation) -> Option<SurfacePlane> {
    if let Some(s) = &scene.surface {
        let n = Vector3::from(s.normal);
        return Some(SurfacePlane {
            point: s.point.into(),
            normal: n / n.norm(),
        });
    }
    if let Some(b) = &scene.bed {
        return Some(SurfacePlane {
            point: Vector3::new(
                0.5 * (b.min[0] + b.max[0]),
                0.5 * (b.min[1] + b.max[1]),
                b.max[2],
            ),
            normal: Vector3::z(),
        });
    }
    let g = Vector3::from(scene.simulation.gravity);
    let n = if g.norm() > 0.0 {
        -g / g.norm()
    } else {
        Vector3::z()
    };
    let top = sim
        .positions()
        .iter()
        .zip(sim.radii())
        .map(|(x, r)| Vector3::from(*x).dot(&n) + r)
        .fold(f64::NEG_INFINITY, f64::max);
    top.is_finite().then(|| SurfacePlane {
        point: n * top,
        normal: n,
    })
}

/// What a run produced.
#[derive(Debug, Clone)]
pub struct RunRecord {
    /// The content of `summary.json`.
    pub summary: serde_json::Value,
    /// The time history (as in `history.csv`).
    pub history: History,
    /// Snapshots written (0 without an output directory).
    pub snapshots: usize,
    /// How the run ended.
    pub end: RunEnd,
}

/// Why [`run`] failed.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// The engine stopped the run (a stability guard); the outputs up to
    /// the abort are written and in `record`.
    #[error("{error}")]
    Engine {
        /// The engine's error.
        error: EngineError,
        /// What was recorded up to it.
        record: Box<RunRecord>,
    },
    /// An output could not be written (the run stopped there).
    #[error(transparent)]
    Output(#[from] OutputError),
    /// A checkpoint could not be written, or the one to resume from not
    /// used (missing, damaged, from another scene).
    #[error(transparent)]
    Checkpoint(#[from] CheckpointError),
}

/// The history columns for a run with or without a projectile, and with
/// or without crushable grains (then `crushing` follows `rolling`).
pub fn history_columns(projectile: bool, crushing: bool) -> Vec<&'static str> {
    let mut c = vec![
        "kinetic",
        "rotational",
        "projectile_kinetic",
        "elastic",
        "damping",
        "friction",
        "rolling",
        "gravity_work",
        "balance",
    ];
    if crushing {
        c.insert(7, "crushing");
    }
    if projectile {
        c.extend([
            "projectile_x",
            "projectile_y",
            "projectile_z",
            "projectile_vx",
            "projectile_vy",
            "projectile_vz",
            "projectile_fx",
            "projectile_fy",
            "projectile_fz",
        ]);
    }
    c
}

fn history_row(sim: &Simulation) -> Vec<f64> {
    let e = sim.energy();
    let mut row = vec![
        e.kinetic,
        e.rotational,
        e.projectile_kinetic,
        e.elastic,
        e.damping,
        e.friction,
        e.rolling,
        e.gravity_work,
        e.balance,
    ];
    if sim.crushes() {
        row.insert(7, e.crushing);
    }
    if let (Some(x), Some(v), Some(f)) = (
        sim.projectile_position(),
        sim.projectile_velocity(),
        sim.projectile_force(),
    ) {
        row.extend(x.into_iter().chain(v).chain(f));
    }
    row
}

/// The first step after `step` at which an event of period `interval` \[s\]
/// falls due (the first step at or after `k · interval`); every step for 0.
fn next_due(step: u64, dt: f64, interval: f64) -> u64 {
    if interval.is_nan() || interval <= 0.0 {
        return step + 1;
    }
    let due = |k: f64| ((k * interval / dt) - 1e-9).ceil().max(0.0) as u64;
    let mut k = (step as f64 * dt / interval).floor();
    while due(k) <= step {
        k += 1.0;
    }
    due(k)
}

/// Writes snapshots and keeps the `.pvd` in step.
#[derive(Debug)]
pub(super) struct Snapshots {
    /// The output directory.
    pub dir: PathBuf,
    /// The `.pvd` entries so far.
    pub series: PvdSeries,
    /// Snapshots written.
    pub count: usize,
    /// Step of the last snapshot.
    pub last_step: Option<u64>,
}

impl Snapshots {
    fn write(&mut self, sim: &Simulation, mesh: Option<&SurfaceMesh>) -> Result<(), OutputError> {
        let sub = self.dir.join("snapshots");
        // Every time: a resumed run may find the directory gone.
        std::fs::create_dir_all(&sub).map_err(|e| OutputError::io(&sub, e))?;
        let (x, r) = (sim.positions(), sim.radii());
        let (v, w) = (sim.velocities(), sim.angular_velocities());
        let frame = ParticleFrame {
            positions: &x,
            radii: &r,
            velocities: &v,
            angular_velocities: &w,
        };
        let name = snapshot_name("particles", self.count);
        write_text(&sub.join(&name), &particles_vtp(&frame, &[])?)?;
        self.series
            .push(sim.time(), 0, &format!("snapshots/{name}"))?;
        if let (Some(m), Some(x), Some(q)) = (
            mesh,
            sim.projectile_position(),
            sim.projectile_orientation(),
        ) {
            let q =
                UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q[0], q[1], q[2], q[3]));
            let name = snapshot_name("projectile", self.count);
            write_text(
                &sub.join(&name),
                &surface_vtp(&m.placed(x, &q), &m.triangles, &[])?,
            )?;
            self.series
                .push(sim.time(), 1, &format!("snapshots/{name}"))?;
        }
        if let Some(d) = sim.deformable() {
            let name = snapshot_name("projectile", self.count);
            write_text(&sub.join(&name), &fe_surface_vtp(d.body())?)?;
            self.series
                .push(sim.time(), 1, &format!("snapshots/{name}"))?;
        }
        self.series.write(&self.dir.join("snapshots.pvd"))?;
        self.count += 1;
        self.last_step = Some(sim.step_count());
        Ok(())
    }
}

/// Runs `sim` to its duration following `plan` (see the module doc);
/// `progress` is called after every chunk. An engine abort still writes
/// the summary, history and a last snapshot, and is returned as
/// [`RunError::Engine`] with the record.
pub fn run(
    sim: &mut Simulation,
    plan: &RunPlan,
    progress: impl FnMut(&Simulation) -> ControlFlow<()>,
) -> Result<RunRecord, RunError> {
    let clock = Instant::now();
    if let Some(d) = &plan.out_dir {
        prepare_output_dir(d)?;
    }
    let mut rec = fresh_records(sim, plan)?;
    if let Some(s) = &mut rec.snaps {
        s.write(sim, plan.projectile_mesh.as_ref())?;
    }
    drive(sim, plan, rec, None, clock, progress)
}

/// Resumes the run whose output directory is `plan.out_dir` from its
/// checkpoint: `sim` must be freshly assembled from the scene that wrote
/// it (else [`RunError::Checkpoint`], before anything is written). Ends
/// in the state, history, snapshots and summary of the uninterrupted run
/// (bit for bit; only wall times, step counts of this invocation and
/// `run.resumed_from_step` differ).
pub fn resume(
    sim: &mut Simulation,
    plan: &RunPlan,
    progress: impl FnMut(&Simulation) -> ControlFlow<()>,
) -> Result<RunRecord, RunError> {
    let clock = Instant::now();
    let dir = plan
        .out_dir
        .as_ref()
        .ok_or_else(|| CheckpointError::NoDirectory {
            dir: PathBuf::new(),
            why: "no output directory was named",
        })?;
    let file = checkpoint::file::read(dir)?;
    let path = checkpoint::file::path_in(dir);
    sim.restore(&file, &path)?;
    let mut rec = fresh_records(sim, plan)?;
    rec.restore_from(&file, &path)?;
    prepare_output_dir(dir)?;
    checkpoint::file::remove_stale_temporaries(dir);
    drive(sim, plan, rec, Some(file.step), clock, progress)
}

/// The records of a run starting from `sim`'s current state: a history
/// row now, rows and snapshots due from now.
fn fresh_records(sim: &Simulation, plan: &RunPlan) -> Result<Records, RunError> {
    let dt = sim.dt();
    let e0 = sim.energy();
    let mut history = History::new(&history_columns(
        sim.projectile_position().is_some(),
        sim.crushes(),
    ))?;
    history.push(sim.time(), &history_row(sim))?;
    let snaps = match (&plan.out_dir, plan.snapshot_interval) {
        (Some(d), Some(_)) => Some(Snapshots {
            dir: d.clone(),
            series: PvdSeries::new(),
            count: 0,
            last_step: None,
        }),
        _ => None,
    };
    Ok(Records {
        history,
        snaps,
        next_row: next_due(sim.step_count(), dt, plan.history_interval),
        next_snap: next_due(sim.step_count(), dt, plan.snapshot_interval.unwrap_or(0.0)),
        last_row: sim.step_count(),
        initial_energy: e0.balance - e0.gravity_work + e0.stored() + e0.dissipated(),
    })
}

/// Writes the engine state and `rec` as the checkpoint of `dir`, and the
/// history so far beside it.
fn write_checkpoint(sim: &Simulation, rec: &Records, dir: &Path) -> Result<(), RunError> {
    let mut f = sim.checkpoint()?;
    let mut e = Encoder::new();
    rec.save_state(&mut e);
    f.add(DRIVER, e);
    checkpoint::file::write(dir, &f)?;
    rec.history.write(&dir.join("history.csv"))?;
    Ok(())
}

/// The time loop of [`run`] and [`resume`], then the closing outputs.
fn drive(
    sim: &mut Simulation,
    plan: &RunPlan,
    mut rec: Records,
    resumed_from: Option<u64>,
    clock: Instant,
    mut progress: impl FnMut(&Simulation) -> ControlFlow<()>,
) -> Result<RunRecord, RunError> {
    let dt = sim.dt();
    let first_step = sim.step_count();
    let total = ((sim.duration() / dt) - 1e-9).ceil().max(0.0) as u64;
    let mesh = plan.projectile_mesh.as_ref();
    let snap_interval = plan.snapshot_interval.unwrap_or(0.0);
    let ckpt = plan.out_dir.as_deref().zip(plan.checkpoint_interval);
    let mut next_ckpt = ckpt.map_or(u64::MAX, |(_, c)| next_due(first_step, dt, c));
    let mut last_ckpt = resumed_from;
    // `callback_every_s = 0`: a callback after every step, from the first.
    let mut chunk: u64 = if plan.callback_every_s > 0.0 { 16 } else { 1 };
    let mut end = RunEnd::Completed;
    let mut abort = None;
    while sim.step_count() < total {
        let before = sim.step_count();
        let mut target = total.min(before + chunk).min(rec.next_row).min(next_ckpt);
        if rec.snaps.is_some() {
            target = target.min(rec.next_snap);
        }
        let t = Instant::now();
        if let Err(e) = sim.step(target - before) {
            end = RunEnd::Aborted(e.to_string());
            abort = Some(e);
            break;
        }
        let secs = t.elapsed().as_secs_f64();
        let step = sim.step_count();
        if step >= rec.next_row {
            rec.history.push(sim.time(), &history_row(sim))?;
            rec.last_row = step;
            rec.next_row = next_due(step, dt, plan.history_interval);
        }
        if let Some(s) = &mut rec.snaps {
            if step >= rec.next_snap {
                s.write(sim, mesh)?;
                if let Some(d) = &plan.out_dir {
                    rec.history.write(&d.join("history.csv"))?;
                }
                rec.next_snap = next_due(step, dt, snap_interval);
            }
        }
        if let Some((d, c)) = ckpt {
            if step >= next_ckpt {
                write_checkpoint(sim, &rec, d)?;
                last_ckpt = Some(step);
                next_ckpt = next_due(step, dt, c);
            }
        }
        // Aim at `callback_every_s` per chunk from the rate just seen.
        let rate = (target - before) as f64 / secs.max(1e-9);
        chunk = ((rate * plan.callback_every_s) as u64).clamp(1, 1 << 20);
        if progress(sim).is_break() {
            end = RunEnd::Interrupted;
            // A stopped run can be resumed from where it stopped.
            if let Some((d, _)) = ckpt.filter(|_| last_ckpt != Some(step)) {
                write_checkpoint(sim, &rec, d)?;
            }
            break;
        }
    }
    let step = sim.step_count();
    if rec.last_row != step {
        rec.history.push(sim.time(), &history_row(sim))?;
    }
    if let Some(s) = &mut rec.snaps {
        if s.last_step != Some(step) {
            s.write(sim, mesh)?;
        }
    }
    let measures = plan
        .surface
        .as_ref()
        .and_then(|surface| sim.penetration_measures(surface));
    let mut warnings = Vec::new();
    if let Some(b) = sim.bed_report() {
        warnings.extend(b.warnings.iter().map(|w| format!("bed: {w}")));
    }
    if sim.projectile_position().is_some() && measures.is_none() {
        warnings.push(
            "penetration not measured: no soil surface (no [surface], [bed] or particles) or no line of flight"
                .into(),
        );
    }
    let snapshots = rec.snaps.as_ref().map_or(0, |s| s.count);
    let summary = summary_json(
        sim,
        &SummaryInput {
            measures: measures.as_ref(),
            reference: plan.reference.as_ref(),
            initial_energy: rec.initial_energy,
            wall_time_s: clock.elapsed().as_secs_f64(),
            steps: step - first_step,
            resumed_from_step: resumed_from,
            end: &end,
            snapshots,
            warnings: &warnings,
            formulas: plan.formulas.as_ref(),
            surface_normal: plan.surface.as_ref().map(|s| s.normal),
        },
    );
    if let Some(d) = &plan.out_dir {
        rec.history.write(&d.join("history.csv"))?;
        let text = serde_json::to_string_pretty(&summary)
            .map_err(|e| OutputError::Invalid(format!("cannot serialise the summary: {e}")))?;
        let path = d.join("summary.json");
        write_atomic(&path, text.as_bytes()).map_err(|e| OutputError::io(&path, e))?;
    }
    let record = RunRecord {
        summary,
        history: rec.history,
        snapshots,
        end,
    };
    match abort {
        Some(error) => Err(RunError::Engine {
            error,
            record: Box::new(record),
        }),
        None => Ok(record),
    }
}
