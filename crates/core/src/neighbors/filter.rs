//! A second, tighter level of the Verlet lists: of a rebuild's candidates
//! (within the skin), those within a fraction of it, re-chosen without a
//! cell search or a re-sort whenever the particles may have crossed that
//! margin.
//!
//! A candidate that does not touch costs the kernel a branch, its zero
//! records and a zeroed history every step; in a settled bed 38 % of the
//! skin's candidates are such. The filter keeps, per particle and in the
//! same (sorted) slot order, the candidates `j` with
//! `|x_i − x_j| < r_i + r_j + margin` and those with a history, and every
//! wall slot. A dropped candidate is apart (no history), and stays apart
//! while every particle has moved less than `margin / 2` since the filter.
//!
//! Bit for bit the same forces, torques and books as the unfiltered lists:
//! an apart slot adds nothing to its particle's sum, writes a zero record
//! that its partner's gather subtracts (`x − (+0) = x` exactly) or adds to
//! a torque sum that started from +0 and so is never −0 (`x + (+0) = x`),
//! and books nothing once its history is zero.
//!
//! The pairs of an [`Exclusions`] list (overlapping sibling fragments) are
//! left out whatever their distance; they never have a history.

use super::exclusion::Exclusions;
use super::verlet::{build_reverse, ContactBlock, ContactLists};
use crate::contact::V3;
use rayon::prelude::*;

/// A rebuild's candidates (partners per particle), kept to re-filter from.
#[derive(Debug, Clone, Default)]
pub struct Candidates {
    /// Per block: `(offsets, partner)` as in [`ContactBlock`].
    blocks: Vec<(Vec<u32>, Vec<u32>)>,
}

impl Candidates {
    /// The candidates of freshly built `lists`.
    pub fn of(lists: &ContactLists) -> Self {
        Self {
            blocks: lists
                .blocks
                .iter()
                .map(|b| (b.offsets.clone(), b.partner.clone()))
                .collect(),
        }
    }

    /// Heap bytes held.
    pub fn bytes(&self) -> usize {
        self.blocks
            .iter()
            .map(|(o, p)| (o.capacity() + p.capacity()) * 4)
            .sum()
    }
}

/// `lists` re-chosen from `all` (the same rebuild's candidates) at
/// `position`/`radius`: the candidates within `margin` of touching and those
/// with a history in `lists`, whose histories move along, less the pairs
/// `exclude` lists; wall slots as they are.
pub fn refilter(
    lists: &ContactLists,
    all: &Candidates,
    (position, radius): (&[V3], &[f64]),
    margin: f64,
    exclude: &Exclusions,
) -> ContactLists {
    let blocks: Vec<ContactBlock> = lists
        .blocks
        .par_iter()
        .zip(all.blocks.par_iter())
        .map(|(blk, cand)| filter_block(blk, cand, lists, (position, radius), margin, exclude))
        .collect();
    let stride = lists.layout.stride();
    let mut out = ContactLists {
        layout: lists.layout,
        blocks,
        ..Default::default()
    };
    let mut start = 0;
    for blk in &mut out.blocks {
        blk.out_start = start;
        start += blk.partner.len();
    }
    out.out = vec![V3::zeros(); start * stride];
    build_reverse(&mut out, position.len());
    out
}

/// [`refilter`] for one block: `blk` the current one, `cand` its candidates.
fn filter_block(
    blk: &ContactBlock,
    (offsets, partner): &(Vec<u32>, Vec<u32>),
    lists: &ContactLists,
    (position, radius): (&[V3], &[f64]),
    margin: f64,
    exclude: &Exclusions,
) -> ContactBlock {
    let lay = lists.layout;
    let mut new = ContactBlock {
        first: blk.first,
        count: blk.count,
        offsets: Vec::with_capacity(blk.count + 1),
        wall_offsets: blk.wall_offsets.clone(),
        wall_face: blk.wall_face.clone(),
        wall_hist_t: blk.wall_hist_t.clone(),
        wall_hist_r: blk.wall_hist_r.clone(),
        wall_hist_m: blk.wall_hist_m.clone(),
        wall_hist_n: blk.wall_hist_n.clone(),
        ..Default::default()
    };
    new.offsets.push(0);
    let zero = V3::zeros();
    for l in 0..blk.count {
        let i = blk.first + l;
        let (xi, ri) = (position[i], radius[i]);
        // Both runs are sorted by partner: walk the current one alongside.
        let mut cur = blk.offsets[l] as usize;
        let cur_end = blk.offsets[l + 1] as usize;
        for &j in &partner[offsets[l] as usize..offsets[l + 1] as usize] {
            while cur < cur_end && blk.partner[cur] < j {
                cur += 1;
            }
            let here = cur < cur_end && blk.partner[cur] == j;
            let h = |on: bool, a: &[V3]| if on && here { a[cur] } else { zero };
            let (ht, hr, hm) = (
                h(lay.tangential, &blk.hist_t),
                h(lay.rolling, &blk.hist_r),
                h(lay.rolling_torque, &blk.hist_m),
            );
            let hn = if lay.normal && here {
                blk.hist_n[cur]
            } else {
                0.0
            };
            let history = ht != zero || hr != zero || hm != zero || hn != 0.0;
            let ju = j as usize;
            let cut = ri + radius[ju] + margin;
            let near = history || (xi - position[ju]).norm_squared() < cut * cut;
            if near && !exclude.excludes(i, ju) {
                new.partner.push(j);
                if lay.tangential {
                    new.hist_t.push(ht);
                }
                if lay.rolling {
                    new.hist_r.push(hr);
                }
                if lay.rolling_torque {
                    new.hist_m.push(hm);
                }
                if lay.normal {
                    new.hist_n.push(hn);
                }
            }
        }
        new.offsets.push(new.partner.len() as u32);
    }
    new
}
