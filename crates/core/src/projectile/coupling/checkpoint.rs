//! [`Checkpointable`] for the rigid projectile: the body, the last contact
//! force and torque, the candidates with their contact histories (in their
//! order: internal particle index, valid for the saved particle order), the
//! reference of the last candidate build, the predicted velocities, and the
//! trajectory record with its sampling clock. The kernels, the shape and
//! the constants of assembly come from the scene.

use super::{Candidate, ProjectileCoupling};
use crate::checkpoint::{CheckpointError, Checkpointable, Decoder, Encoder};

impl Checkpointable for ProjectileCoupling {
    fn save_state(&self, e: &mut Encoder) {
        let s = &self.state;
        s.body.save_state(e);
        e.v3(&s.force);
        e.v3(&s.torque);
        e.len(s.candidates.len());
        for c in &s.candidates {
            e.u32(c.index);
            e.u32(c.id);
            e.v3(&c.hist_t);
            e.v3(&c.hist_r);
            e.v3(&c.hist_m);
            e.f64(c.hist_n);
        }
        e.v3(&self.at_build);
        e.v3(&self.predicted.0);
        e.v3(&self.predicted.1);
        e.f64(self.r_min);
        self.track.save_state(e);
    }

    fn restore_state(&mut self, d: &mut Decoder) -> Result<(), CheckpointError> {
        let s = &mut self.state;
        s.body.restore_state(d)?;
        s.force = d.v3()?;
        s.torque = d.v3()?;
        let n = d.len(88)?;
        s.candidates = (0..n)
            .map(|_| {
                Ok(Candidate {
                    index: d.u32()?,
                    id: d.u32()?,
                    hist_t: d.v3()?,
                    hist_r: d.v3()?,
                    hist_m: d.v3()?,
                    hist_n: d.f64()?,
                })
            })
            .collect::<Result<_, CheckpointError>>()?;
        // `add_to_particles` finds each block's candidates by bisection.
        if !s.candidates.windows(2).all(|w| w[0].index < w[1].index) {
            return Err(d.damaged("projectile candidates are not in ascending particle order"));
        }
        self.at_build = d.v3()?;
        self.predicted = (d.v3()?, d.v3()?);
        let r_min = d.f64()?;
        if r_min.to_bits() != self.r_min.to_bits() {
            return Err(CheckpointError::Mismatch(format!(
                "the smallest grain radius differs ({r_min:e} m in the checkpoint, {:e} m here)",
                self.r_min
            )));
        }
        self.track.restore_state(d)
    }
}

impl ProjectileCoupling {
    /// Whether every candidate names a particle of a store of `n`.
    pub(crate) fn candidates_fit(&self, n: usize) -> bool {
        self.state.candidates.iter().all(|c| (c.index as usize) < n)
    }
}
