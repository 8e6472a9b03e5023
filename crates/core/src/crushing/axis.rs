//! The loading axis of a grain about to split: the direction of its
//! largest contact force this step (its sign does not matter, the two
//! fragments sit symmetrically on it).

use crate::contact::V3;
use crate::neighbors::verlet::ContactLists;
use crate::neighbors::BLOCK;

/// The largest particle–particle contact force on internal particle `i` in
/// `lists` this step, as (magnitude, force) — `None` if it has no
/// touching contact there. Reads the same records as
/// [`crate::contact::kernel::ContactClass::max_contact_force`].
pub fn largest_contact(lists: &ContactLists, i: usize) -> Option<(f64, V3)> {
    let stride = lists.layout.stride();
    let mut best: Option<(f64, V3)> = None;
    let mut consider = |f: V3| {
        let m = f.norm();
        if m > 0.0 && best.is_none_or(|(b, _)| m > b) {
            best = Some((m, f));
        }
    };
    if let Some(blk) = lists.blocks.get(i / BLOCK) {
        let l = i - blk.first;
        if l < blk.count {
            for k in blk.offsets[l] as usize..blk.offsets[l + 1] as usize {
                consider(lists.out[(blk.out_start + k) * stride]);
            }
        }
    }
    if i + 1 < lists.rev_offsets.len() {
        let (s, e) = (
            lists.rev_offsets[i] as usize,
            lists.rev_offsets[i + 1] as usize,
        );
        for &g in &lists.rev[s..e] {
            consider(lists.out[g as usize]);
        }
    }
    best
}

/// The unit axis of the largest of `forces` (the first of equal ones);
/// `+z` when there is none (a grain picked by a contact it no longer
/// has cannot occur: the criterion reads the same forces).
pub fn unit_axis(forces: impl IntoIterator<Item = (f64, V3)>) -> V3 {
    let mut best: Option<(f64, V3)> = None;
    for (m, f) in forces {
        if best.is_none_or(|(b, _)| m > b) {
            best = Some((m, f));
        }
    }
    best.map_or(V3::z(), |(m, f)| f / m)
}
