//! [`Checkpointable`] for the FE surface's coupling to the particles: the
//! candidates with their contact histories (ascending internal particle
//! index, valid for the saved particle order) and triangle ranges, the
//! triangle lists, the node positions of the last candidate build (the
//! rebuild trigger), and the last step's contact stats and totals. The
//! kernels come from the scene; the per-step scratch (predicted node
//! velocities, slots, tunnelling) is rewritten by every
//! [`SurfaceCoupling::compute`] before it is read. The nodes' external
//! (contact) forces belong to the body and are saved beside this state by
//! [`crate::Simulation::checkpoint`].

use super::{SurfaceCandidate, SurfaceCoupling};
use crate::checkpoint::{CheckpointError, Checkpointable, Decoder, Encoder};

/// Bytes of one saved candidate (4 × u32 + 3 × V3 + f64).
const CANDIDATE_BYTES: usize = 16 + 72 + 8;

impl Checkpointable for SurfaceCoupling {
    fn save_state(&self, e: &mut Encoder) {
        e.len(self.candidates.len());
        for c in &self.candidates {
            for v in [c.index, c.id, c.start, c.end] {
                e.u32(v);
            }
            e.v3(&c.hist_t);
            e.v3(&c.hist_r);
            e.v3(&c.hist_m);
            e.f64(c.hist_n);
        }
        e.u32s(&self.tris);
        e.v3s(&self.at_build);
        self.stats.save_state(e);
        e.v3(&self.force_on_particles);
        e.v3(&self.moment_on_particles);
    }

    fn restore_state(&mut self, d: &mut Decoder) -> Result<(), CheckpointError> {
        let n = d.len(CANDIDATE_BYTES)?;
        self.candidates = (0..n)
            .map(|_| {
                Ok(SurfaceCandidate {
                    index: d.u32()?,
                    id: d.u32()?,
                    start: d.u32()?,
                    end: d.u32()?,
                    hist_t: d.v3()?,
                    hist_r: d.v3()?,
                    hist_m: d.v3()?,
                    hist_n: d.f64()?,
                })
            })
            .collect::<Result<_, CheckpointError>>()?;
        self.tris = d.u32s()?;
        self.at_build = d.v3s()?;
        self.stats.restore_state(d)?;
        self.force_on_particles = d.v3()?;
        self.moment_on_particles = d.v3()?;
        // `add_to_particles` finds each block's candidates by bisection.
        if !self.candidates.windows(2).all(|w| w[0].index < w[1].index) {
            return Err(d.damaged("surface candidates are not in ascending particle order"));
        }
        let t = self.tris.len() as u32;
        if !self
            .candidates
            .iter()
            .all(|c| c.start <= c.end && c.end <= t)
        {
            return Err(d.damaged("a surface candidate's triangle range is out of bounds"));
        }
        self.slots.clear();
        self.predicted.clear();
        self.tunnelling = None;
        Ok(())
    }
}

impl SurfaceCoupling {
    /// Whether the restored state fits a body of `nodes` nodes and
    /// `triangles` surface triangles and a particle store whose input ids
    /// (internal order) are `ids`.
    pub(crate) fn state_fits(&self, nodes: usize, triangles: usize, ids: &[u32]) -> bool {
        self.at_build.len() == nodes
            && self.tris.iter().all(|&t| (t as usize) < triangles)
            && self
                .candidates
                .iter()
                .all(|c| ids.get(c.index as usize) == Some(&c.id))
    }
}
