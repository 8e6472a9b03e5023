//! The trajectory record of a projectile's centre of mass, sampled on a
//! fixed clock (rigid and deformable projectiles alike), and its checkpoint.

use super::coupling::{next_multiple, ProjectileSample};
use super::measures::{
    measure, PenetrationMeasures, ProjectileExtent, SkidCriteria, SurfacePlane, TrajectorySample,
};
use crate::checkpoint::{CheckpointError, Checkpointable, Decoder, Encoder};
use crate::contact::V3;

/// Samples of (time, centre of mass, velocity, contact force) every
/// `interval` simulated seconds.
#[derive(Debug, Clone)]
pub struct Trajectory {
    interval: f64,
    next_sample: f64,
    samples: Vec<ProjectileSample>,
}

impl Trajectory {
    /// An empty record sampling every `interval` seconds from t = 0.
    pub fn new(interval: f64) -> Self {
        Trajectory {
            interval,
            next_sample: 0.0,
            samples: Vec::new(),
        }
    }

    /// Appends a sample if `time` has reached the next sampling time (to
    /// within 1e-9 of the interval, against rounding in `step · dt`).
    pub fn record(&mut self, time: f64, position: V3, velocity: V3, force: V3) {
        if time < self.next_sample - 1e-9 * self.interval {
            return;
        }
        self.samples.push(ProjectileSample {
            time,
            position: position.into(),
            velocity: velocity.into(),
            force: force.into(),
        });
        self.next_sample = next_multiple(time, self.interval);
    }

    /// Sets the sampling interval \[s\] (0: every step); the next sample is
    /// taken at the next multiple of it after `time`.
    pub fn set_interval(&mut self, interval: f64, time: f64) {
        self.interval = interval;
        self.next_sample = next_multiple(time, interval);
    }

    /// The samples so far.
    pub fn samples(&self) -> &[ProjectileSample] {
        &self.samples
    }

    /// Penetration measures of the record, with the current centre
    /// `position` and `velocity` at `time` appended, against `surface`;
    /// `extent(d, n)` gives the body's extent for the initial unit line of
    /// flight `d` and the unit surface normal `n`. `None` when they cannot
    /// be taken (it started at rest; bad input to [`measure`]).
    pub fn measures(
        &self,
        surface: &SurfacePlane,
        time: f64,
        position: V3,
        velocity: V3,
        diameter: f64,
        extent: impl FnOnce(&V3, &V3) -> ProjectileExtent,
    ) -> Option<PenetrationMeasures> {
        let samples = self.with_current(time, position, velocity);
        let v0 = samples.first()?.velocity;
        let s0 = v0.norm();
        if !(s0.is_finite() && s0 > 0.0) {
            return None;
        }
        let e = extent(&(v0 / s0), &(surface.normal / surface.normal.norm()));
        measure(&samples, surface, &e, &SkidCriteria::for_diameter(diameter)).ok()
    }

    /// The record as measure input, with the state at `time` appended when
    /// it is newer than the last sample.
    fn with_current(&self, time: f64, position: V3, velocity: V3) -> Vec<TrajectorySample> {
        let mut out: Vec<TrajectorySample> = self
            .samples
            .iter()
            .map(|s| TrajectorySample {
                time: s.time,
                position: s.position.into(),
                velocity: s.velocity.into(),
            })
            .collect();
        if out.last().is_none_or(|s| s.time < time) {
            out.push(TrajectorySample {
                time,
                position,
                velocity,
            });
        }
        out
    }
}

fn arr(v: [f64; 3], e: &mut Encoder) {
    v.iter().for_each(|&x| e.f64(x));
}

fn read_arr(d: &mut Decoder) -> Result<[f64; 3], CheckpointError> {
    Ok([d.f64()?, d.f64()?, d.f64()?])
}

impl Checkpointable for Trajectory {
    fn save_state(&self, e: &mut Encoder) {
        e.f64(self.interval);
        e.f64(self.next_sample);
        e.len(self.samples.len());
        for p in &self.samples {
            e.f64(p.time);
            arr(p.position, e);
            arr(p.velocity, e);
            arr(p.force, e);
        }
    }

    fn restore_state(&mut self, d: &mut Decoder) -> Result<(), CheckpointError> {
        self.interval = d.f64()?;
        self.next_sample = d.f64()?;
        let n = d.len(80)?;
        self.samples = (0..n)
            .map(|_| {
                Ok(ProjectileSample {
                    time: d.f64()?,
                    position: read_arr(d)?,
                    velocity: read_arr(d)?,
                    force: read_arr(d)?,
                })
            })
            .collect::<Result<_, CheckpointError>>()?;
        Ok(())
    }
}
