//! The scalar end of a chunk: the lanes' terms added in slot order, as the
//! scalar kernel adds them, to the books and to each particle's sums, and
//! each particle closed after its last slot (its wall contacts, out of line
//! as few particles have any, then its sums stored).

use super::lanes::Lanes;
use super::triage::Touching;
use super::{L, R, ROOM, T};
use crate::contact::kernel::{share, store_sums, wall_contacts, ClassParams, KernelState, Store};
use crate::contact::{ContactStats, V3};
use crate::neighbors::verlet::ContactBlock;

/// Closes block particle `l`: its wall contacts (if any) added to its sums
/// `fi`, `ti` and the books `stats`, then the sums stored; returns the books.
#[inline(always)]
pub(super) fn close<const ENERGY: bool>(
    blk: &mut ContactBlock,
    l: usize,
    st: &KernelState,
    single: ClassParams,
    (mut fi, mut ti, mut stats): (V3, V3, ContactStats),
    (force, torque): (&mut [V3], &mut [V3]),
    store: Store,
) -> ContactStats {
    if blk.wall_offsets[l] != blk.wall_offsets[l + 1] {
        (fi, ti, stats) = walls::<ENERGY>(blk, l, st, single, (fi, ti, stats));
    }
    store_sums::<T, R>((fi, ti), (force, torque), l, store);
    stats
}

/// The touching entries `0..ready` of `t` (their terms in `r`) in slot
/// order: each one's books and its owner's sums added after the particles
/// before its owner are closed, and its partner's share where the partner
/// takes it straight ([`share`]). `open`: the particle `l` whose sums `fi`,
/// `ti` are open and the books `s`, as they end, returned.
#[inline(always)]
pub(super) fn drain<const ENERGY: bool>(
    blk: &mut ContactBlock,
    st: &KernelState,
    single: ClassParams,
    (t, r, ready): (&Touching, &Lanes, usize),
    (mut l, mut fi, mut ti, mut s): (usize, V3, V3, ContactStats),
    (force, torque): (&mut [V3], &mut [V3]),
    store: Store,
) -> (usize, V3, V3, ContactStats) {
    // (The books `s` by value, which nothing borrows, so that they can stay
    // in registers.)
    let first = blk.first;
    for e in 0..ready {
        let i = t.ii[e] as usize;
        while first + l < i {
            s = close::<ENERGY>(blk, l, st, single, (fi, ti, s), (force, torque), store);
            (fi, ti) = (V3::zeros(), V3::zeros());
            l += 1;
        }
        let v = |a: &[[f64; ROOM]; 3]| V3::new(a[0][e], a[1][e], a[2][e]);
        let stats = &mut s;
        if ENERGY {
            stats.elastic += r.energy_n[e];
        }
        stats.damping += r.damp_n[e];
        stats.friction -= r.change[e];
        // One of the two is `+0`: adding it changes no sum (a sum that
        // starts at `+0` is never `−0`).
        stats.friction += r.work[e];
        stats.damping += r.damp_t[e];
        if ENERGY {
            stats.elastic += r.stored[e];
        }
        stats.contacts += 1;
        fi += v(&r.force);
        ti += v(&r.t_i);
        // The partner's share: the terms of its record.
        let rec = (v(&r.force), v(&r.t_j));
        share::<T, R>(rec, t.jj[e] as usize, (&mut *force, &mut *torque), store);
    }
    (l, fi, ti, s)
}

/// The wall contacts of block particle `l` (of the wide class) added to
/// its sums `fi`, `ti` and to the books `stats`, which it returns: out of
/// line and by value, as few particles have any, so that the slots' loop
/// keeps its sums in registers.
#[inline(never)]
fn walls<const ENERGY: bool>(
    blk: &mut ContactBlock,
    l: usize,
    st: &KernelState,
    single: ClassParams,
    (mut fi, mut ti, mut stats): (V3, V3, ContactStats),
) -> (V3, V3, ContactStats) {
    let i = blk.first + l;
    let own = (
        st.position[i],
        (
            st.velocity[i],
            st.angular_velocity[i],
            st.radius[i],
            st.mass[i],
        ),
    );
    let sums = (&mut fi, &mut ti);
    wall_contacts::<L, T, R, ENERGY>(blk, l, st, single, own, sums, &mut stats);
    (fi, ti, stats)
}
