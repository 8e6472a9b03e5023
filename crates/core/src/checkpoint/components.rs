//! [`Checkpointable`] for the engine's plain-data components: the particle
//! store (every array, internal order), the energy books, the contact sums
//! of the last step, the rigid body and the excluded sibling fragments.

use super::{CheckpointError, Checkpointable, Decoder, Encoder};
use crate::contact::ContactStats;
use crate::crushing::siblings::Siblings;
use crate::energy::EnergyBooks;
use crate::particles::ParticleStore;
use crate::projectile::RigidBody;
use nalgebra::{Quaternion, UnitQuaternion};

impl Checkpointable for ParticleStore {
    fn save_state(&self, e: &mut Encoder) {
        e.len(self.len());
        for v in [
            &self.position,
            &self.velocity,
            &self.angular_velocity,
            &self.velocity_pred,
            &self.angular_velocity_pred,
            &self.force,
            &self.torque,
            &self.initial_position,
        ] {
            e.v3s(v);
        }
        for v in [&self.radius, &self.mass, &self.inv_mass, &self.inv_inertia] {
            e.f64s(v);
        }
        e.u32s(&self.material);
        e.u32s(&self.id);
        e.bools(&self.active);
    }

    fn restore_state(&mut self, d: &mut Decoder) -> Result<(), CheckpointError> {
        self.restore_grown(d, false)
    }
}

impl ParticleStore {
    /// [`Checkpointable::restore_state`]; with `may_grow` (grains split into
    /// fragments, which append particles) the checkpoint may hold more
    /// particles than this freshly assembled store, never fewer.
    pub fn restore_grown(
        &mut self,
        d: &mut Decoder,
        may_grow: bool,
    ) -> Result<(), CheckpointError> {
        let n = if may_grow {
            let (n, assembled) = (d.len(0)?, self.len());
            if n < assembled {
                return Err(CheckpointError::Mismatch(format!(
                    "particles: the checkpoint holds {n}, fewer than the {assembled} this scene assembles"
                )));
            }
            n
        } else {
            d.len_eq(0, self.len(), "particles")?;
            self.len()
        };
        let v3 = |d: &mut Decoder| -> Result<Vec<_>, CheckpointError> {
            let v = d.v3s()?;
            check_len(v.len(), n)?;
            Ok(v)
        };
        self.position = v3(d)?;
        self.velocity = v3(d)?;
        self.angular_velocity = v3(d)?;
        self.velocity_pred = v3(d)?;
        self.angular_velocity_pred = v3(d)?;
        self.force = v3(d)?;
        self.torque = v3(d)?;
        self.initial_position = v3(d)?;
        let f = |d: &mut Decoder| -> Result<Vec<f64>, CheckpointError> {
            let v = d.f64s()?;
            check_len(v.len(), n)?;
            Ok(v)
        };
        self.radius = f(d)?;
        self.mass = f(d)?;
        self.inv_mass = f(d)?;
        self.inv_inertia = f(d)?;
        self.material = d.u32s()?;
        self.id = d.u32s()?;
        self.active = d.bools()?;
        check_len(self.material.len(), n)?;
        check_len(self.id.len(), n)?;
        check_len(self.active.len(), n)?;
        // `id` must be a permutation of 0..n: output is put back in input order by it.
        let mut seen = vec![false; n];
        for &i in &self.id {
            match seen.get_mut(i as usize) {
                Some(s) if !*s => *s = true,
                _ => {
                    return Err(CheckpointError::Mismatch(
                        "the particle order is not a permutation of the input order".into(),
                    ))
                }
            }
        }
        Ok(())
    }
}

fn check_len(found: usize, n: usize) -> Result<(), CheckpointError> {
    if found == n {
        Ok(())
    } else {
        Err(CheckpointError::Mismatch(format!(
            "a particle array holds {found} values, the scene has {n} particles"
        )))
    }
}

impl Checkpointable for Siblings {
    fn save_state(&self, e: &mut Encoder) {
        e.len(self.len());
        for &(a, b) in self.pairs() {
            e.u32(a);
            e.u32(b);
        }
    }

    /// The pairs only: the caller re-indexes them ([`Siblings::reindex`])
    /// once the particles are restored.
    fn restore_state(&mut self, d: &mut Decoder) -> Result<(), CheckpointError> {
        let n = d.len(8)?;
        let mut pairs = Vec::with_capacity(n);
        for _ in 0..n {
            pairs.push((d.u32()?, d.u32()?));
        }
        self.set_pairs(pairs)
            .map_err(|why| CheckpointError::Mismatch(format!("sibling fragments: {why}")))
    }
}

impl Checkpointable for EnergyBooks {
    fn save_state(&self, e: &mut Encoder) {
        for v in [
            self.initial,
            self.elastic,
            self.damping,
            self.friction,
            self.rolling,
            self.crushing,
            self.removed,
        ] {
            e.f64(v);
        }
    }

    fn restore_state(&mut self, d: &mut Decoder) -> Result<(), CheckpointError> {
        self.initial = d.f64()?;
        self.elastic = d.f64()?;
        self.damping = d.f64()?;
        self.friction = d.f64()?;
        self.rolling = d.f64()?;
        self.crushing = d.f64()?;
        self.removed = d.f64()?;
        Ok(())
    }
}

impl Checkpointable for ContactStats {
    fn save_state(&self, e: &mut Encoder) {
        for v in [
            self.elastic,
            self.damping,
            self.friction,
            self.rolling,
            self.max_overlap,
        ] {
            e.f64(v);
        }
        e.len(self.contacts);
        e.len(self.max_overlap_particle);
    }

    fn restore_state(&mut self, d: &mut Decoder) -> Result<(), CheckpointError> {
        self.elastic = d.f64()?;
        self.damping = d.f64()?;
        self.friction = d.f64()?;
        self.rolling = d.f64()?;
        self.max_overlap = d.f64()?;
        self.contacts = d.u64()? as usize;
        self.max_overlap_particle = d.u64()? as usize;
        Ok(())
    }
}

impl Checkpointable for RigidBody {
    fn save_state(&self, e: &mut Encoder) {
        e.v3(&self.position);
        e.v3(&self.velocity);
        // The quaternion's stored coordinates (i, j, k, w), not renormalised.
        for c in self.orientation.coords.iter() {
            e.f64(*c);
        }
        e.v3(&self.angular_momentum);
        e.f64(self.mass);
        e.v3(&self.inertia);
    }

    fn restore_state(&mut self, d: &mut Decoder) -> Result<(), CheckpointError> {
        self.position = d.v3()?;
        self.velocity = d.v3()?;
        let (i, j, k, w) = (d.f64()?, d.f64()?, d.f64()?, d.f64()?);
        self.orientation = UnitQuaternion::new_unchecked(Quaternion::new(w, i, j, k));
        self.angular_momentum = d.v3()?;
        self.mass = d.f64()?;
        self.inertia = d.v3()?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn store(n: usize) -> ParticleStore {
        let mut p = ParticleStore::default();
        for k in 0..n {
            p.push([k as f64, 0.0, 0.0], [0.0; 3], [0.0; 3], 0.4, 1.0, 0);
        }
        p
    }

    #[test]
    fn a_grown_store_restores_only_where_growth_is_allowed_and_never_shrinks() {
        let mut e = Encoder::new();
        store(3).save_state(&mut e);
        let bytes = e.into_bytes();
        let restore = |n: usize, may_grow: bool| {
            let mut p = store(n);
            let mut d = Decoder::new(&bytes, "engine");
            p.restore_grown(&mut d, may_grow).map(|()| p)
        };
        // 2 assembled, 3 saved (one fragment appended): restored whole.
        let p = restore(2, true).expect("grown");
        assert_eq!(
            (p.len(), p.position[2].x, p.id.clone()),
            (3, 2.0, vec![0, 1, 2])
        );
        // Without split crushing the counts must agree.
        let err = restore(2, false).expect_err("refused").to_string();
        assert!(err.contains("holds 3, this scene assembles 2"), "{err}");
        // Fewer saved than assembled: refused even where growth is allowed.
        let err = restore(4, true).expect_err("refused").to_string();
        assert!(err.contains("holds 3, fewer than the 4"), "{err}");
    }
}
