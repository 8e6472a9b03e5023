//! The sibling fragments of split grains that still overlap and have never
//! been apart: they must not interact (their overlap, 1.17 × the parent's
//! radius, is the parent's own volume, not a contact).
//!
//! Pairs are kept by stable particle ids (input order), so they survive the
//! neighbour sort. **Rule.** A split of grain `a` into `a` and `b` excludes
//! `(a, b)`; every pair `(a, z)` that `a` had stays for `a`, and is copied
//! to `(b, z)` when `b` overlaps `z` at the split (a fragment of a fragment
//! inherits its parent's exclusions with the ex-siblings it still
//! overlaps). A pair is released for good the first step its centres are
//! at least `r_a + r_b` apart (or one of them has left the run); from then
//! on the two are ordinary grains.

use crate::neighbors::exclusion::Exclusions;
use crate::particles::ParticleStore;

/// Excluded sibling pairs by id, with the internal slot of every id.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Siblings {
    /// `(min id, max id)`, sorted.
    pairs: Vec<(u32, u32)>,
    /// Internal index of each id (valid since the last [`Self::reindex`]
    /// and the appends of [`Self::add_split`]).
    slot: Vec<u32>,
}

impl Siblings {
    /// Refreshes the id → internal index map after the particles were
    /// re-sorted (`id`: input index of each internal one).
    pub fn reindex(&mut self, id: &[u32]) {
        self.slot.clear();
        self.slot.resize(id.len(), 0);
        for (k, &i) in id.iter().enumerate() {
            self.slot[i as usize] = k as u32;
        }
    }

    /// Records the split of internal particle `i` into itself and the
    /// appended particle `j` (both already in `p`), with the inherited
    /// exclusions (module doc).
    pub fn add_split(&mut self, p: &ParticleStore, i: usize, j: usize) {
        let (a, b) = (p.id[i], p.id[j]);
        debug_assert_eq!(b as usize, self.slot.len(), "appended in id order");
        self.slot.push(j as u32);
        let inherited: Vec<(u32, u32)> = self
            .pairs
            .iter()
            .filter_map(|&(x, y)| match (x == a, y == a) {
                (true, _) => Some(y),
                (_, true) => Some(x),
                _ => None,
            })
            .filter(|&z| overlap(p, j, self.slot[z as usize] as usize))
            .map(|z| (z.min(b), z.max(b)))
            .collect();
        self.pairs.push((a.min(b), a.max(b)));
        self.pairs.extend(inherited);
        self.pairs.sort_unstable();
        self.pairs.dedup();
    }

    /// Releases the pairs that are apart (or with a particle out of the
    /// run); true if any was released.
    pub fn prune(&mut self, p: &ParticleStore) -> bool {
        let before = self.pairs.len();
        let slot = &self.slot;
        self.pairs.retain(|&(x, y)| {
            let (i, j) = (slot[x as usize] as usize, slot[y as usize] as usize);
            p.active[i] && p.active[j] && overlap(p, i, j)
        });
        self.pairs.len() != before
    }

    /// The pairs in internal indices, for the neighbour filter.
    pub fn exclusions(&self, n: usize) -> Exclusions {
        let slot = &self.slot;
        Exclusions::new(
            n,
            self.pairs
                .iter()
                .map(|&(x, y)| (slot[x as usize], slot[y as usize])),
        )
    }

    /// Excluded pairs now.
    pub fn len(&self) -> usize {
        self.pairs.len()
    }

    /// Whether no pair is excluded.
    pub fn is_empty(&self) -> bool {
        self.pairs.is_empty()
    }

    /// The pairs by id (checkpoints, tests).
    pub fn pairs(&self) -> &[(u32, u32)] {
        &self.pairs
    }

    /// Replaces the pairs (a checkpoint's), which must be as [`Self::pairs`]
    /// gives them: `(min id, max id)` of two different ids, sorted, no
    /// duplicate. The slots are stale until the next [`Self::reindex`].
    pub fn set_pairs(&mut self, pairs: Vec<(u32, u32)>) -> Result<(), &'static str> {
        if pairs.iter().any(|&(a, b)| a >= b) {
            return Err("a pair is not (smaller id, larger id)");
        }
        if pairs.windows(2).any(|w| w[0] >= w[1]) {
            return Err("the pairs are not sorted and distinct");
        }
        self.pairs = pairs;
        Ok(())
    }

    /// Whether every id of a pair is below `n` (the particle count).
    pub fn fits(&self, n: usize) -> bool {
        self.pairs.iter().all(|&(_, b)| (b as usize) < n)
    }
}

/// Whether internal particles `i` and `j` overlap (centres closer than the
/// sum of their radii).
fn overlap(p: &ParticleStore, i: usize, j: usize) -> bool {
    let r = p.radius[i] + p.radius[j];
    (p.position[i] - p.position[j]).norm_squared() < r * r
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::V3;

    #[test]
    fn fragments_of_fragments_inherit_the_overlapping_exclusions_until_apart() {
        let mut p = ParticleStore::default();
        p.push([0.0; 3], [0.0; 3], [0.0; 3], 1.0, 1.0, 0);
        let mut s = Siblings::default();
        s.reindex(&p.id);
        let r1 = 0.5f64.cbrt();
        // 0 → 0 (+x) and 1 (−x).
        let j = p.split(0, r1, V3::x() * (1.0 - r1));
        s.add_split(&p, 0, j);
        assert_eq!(s.pairs(), &[(0, 1)]);
        // 1 → 1 and 2 along y: both still overlap 0, so 2 inherits (0, 2).
        let r2 = r1 * r1;
        let k = p.split(1, r2, V3::y() * (r1 - r2));
        s.add_split(&p, 1, k);
        assert_eq!(s.pairs(), &[(0, 1), (0, 2), (1, 2)]);
        let ex = s.exclusions(p.len());
        assert!(ex.excludes(0, 2) && ex.excludes(1, 2));
        // Fragment 0 moves off: its pairs are released, (1, 2) stays.
        p.position[0].x += 3.0;
        assert!(s.prune(&p));
        assert_eq!(s.pairs(), &[(1, 2)]);
        assert!(!s.prune(&p), "nothing more to release");
        // Released for good: coming back does not exclude again.
        p.position[0].x -= 3.0;
        assert!(!s.prune(&p));
        assert_eq!(s.pairs(), &[(1, 2)]);
    }
}
