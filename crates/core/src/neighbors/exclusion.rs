//! Pairs kept out of the kernel's slots although they are candidates: the
//! sibling fragments of a split grain, which overlap by construction and
//! must not interact until they have separated once (see
//! [`crate::crushing`]).
//!
//! Applied by [`super::filter::refilter`]: the rebuild still lists such a
//! pair as a candidate, so that the first refilter after the pair is
//! released puts it back without a cell search.

/// Excluded pairs in internal indices, with a per-particle flag that keeps
/// the look-up off every pair that cannot be excluded.
#[derive(Debug, Clone, Default)]
pub struct Exclusions {
    /// Whether internal particle `k` is in some excluded pair (empty: none).
    flagged: Vec<bool>,
    /// Excluded pairs `(i, j)`, `i < j`, sorted.
    pairs: Vec<(u32, u32)>,
}

impl Exclusions {
    /// The exclusions of `pairs` (internal indices, any order) among `n` particles.
    pub fn new(n: usize, pairs: impl IntoIterator<Item = (u32, u32)>) -> Self {
        let mut pairs: Vec<(u32, u32)> = pairs
            .into_iter()
            .map(|(a, b)| (a.min(b), a.max(b)))
            .collect();
        pairs.sort_unstable();
        pairs.dedup();
        if pairs.is_empty() {
            return Self::default();
        }
        let mut flagged = vec![false; n];
        for &(a, b) in &pairs {
            flagged[a as usize] = true;
            flagged[b as usize] = true;
        }
        Self { flagged, pairs }
    }

    /// Whether there is no excluded pair.
    pub fn is_empty(&self) -> bool {
        self.pairs.is_empty()
    }

    /// Whether the pair of internal particles `i < j` is excluded.
    #[inline]
    pub fn excludes(&self, i: usize, j: usize) -> bool {
        !self.pairs.is_empty()
            && self.flagged[i]
            && self.flagged[j]
            && self.pairs.binary_search(&(i as u32, j as u32)).is_ok()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn excludes_exactly_the_listed_pairs_in_either_order() {
        let e = Exclusions::new(5, [(3, 1), (1, 4)]);
        assert!(e.excludes(1, 3) && e.excludes(1, 4));
        assert!(!e.excludes(3, 4), "both flagged, pair not listed");
        assert!(!e.excludes(0, 1));
        assert!(Exclusions::new(5, []).is_empty());
    }
}
