//! Partner data fetched into the cache ahead of the kernels.
//!
//! In a step, a particle's data are first touched as the partner of an
//! owner about a slab of cells earlier in the cell order (partners follow
//! their owners in the sorted order; [`crate::neighbors::cell_list`]): a front that moves through the arrays as the owners
//! do, about ten streams at once (position, radius, mass, velocities,
//! spins, and the sums that the shares go to). The hardware prefetchers do
//! not keep that many streams ahead on every processor (on a Zen 5 host
//! with 1 MB of L2 per core, the kernels waited on these loads for most of
//! the step), so the kernels name the particles just past their furthest
//! partner so far, and the processor fetches them while the kernels work.
//! A prefetch changes no value: results are bit for bit the same.

use super::kernel::KernelState;
use super::V3;
use crate::neighbors::verlet::ContactBlock;
use std::ops::Range;

/// Particles past the furthest partner so far whose data are fetched.
/// (16 to 256 measured alike on the bench bed; the front moves about one
/// particle per owner.)
const AHEAD: usize = 64;

/// The front of the partner data fetched so far in a block.
#[derive(Debug, Default)]
pub(super) struct Ahead {
    /// The particles below it have been fetched.
    front: usize,
}

impl Ahead {
    /// The kernel has reached partner `j`: fetches what lies between the
    /// front and `AHEAD` particles past `j` (of `st`'s arrays, and of the
    /// sums `force`, `torque` whose entry 0 is particle `first`; each array
    /// cut to its length by [`lines`]).
    #[inline(always)]
    pub(super) fn past(&mut self, j: usize, st: &KernelState, sums: (&[V3], &[V3], usize)) {
        let range = (j + 1).max(self.front)..j + 1 + AHEAD;
        if range.start < range.end {
            fetch(st, sums, range.clone());
            self.front = range.end;
        }
    }
}

/// Hints the processor to fetch the data the kernels read for partners
/// `range` (position, radius, mass, velocities and spins) and the sums
/// their shares go to (`force`, `torque`, whose entry 0 is particle
/// `first`), into the cache.
#[inline(always)]
fn fetch(st: &KernelState, (force, torque, first): (&[V3], &[V3], usize), range: Range<usize>) {
    let v3 = std::mem::size_of::<V3>();
    for a in [
        st.position,
        st.velocity,
        st.angular_velocity,
        st.velocity_half,
        st.angular_velocity_half,
    ] {
        lines(a.as_ptr().cast(), a.len(), v3, &range);
    }
    lines(st.radius.as_ptr().cast(), st.radius.len(), 8, &range);
    lines(st.mass.as_ptr().cast(), st.mass.len(), 8, &range);
    let own = range.start.max(first) - first..range.end.max(first) - first;
    lines(force.as_ptr().cast(), force.len(), v3, &own);
    lines(torque.as_ptr().cast(), torque.len(), v3, &own);
}

/// Hints the processor to fetch elements `r` of a slot array (the springs
/// of the next chunk of slots, which the wide kernel gathers: gathers do
/// not train the hardware's stream prefetchers on every processor).
#[inline(always)]
pub(super) fn fetch_slots(a: &[V3], r: Range<usize>) {
    lines(a.as_ptr().cast(), a.len(), std::mem::size_of::<V3>(), &r);
}

/// Lines fetched ahead at the head of each of a block's slot arrays (the
/// stream prefetchers take over from there).
const HEAD_LINES: usize = 4;

/// Lines fetched ahead of a block's wall arrays at most (they hold a few
/// dozen entries: the particles near a wall).
const WALL_LINES: usize = 64;

/// Hints the processor to fetch the next block's lists while this one is
/// computed: each block's arrays are their own allocations, so the stream
/// prefetchers meet every one cold, and the wall arrays, read only at the
/// few particles near a wall, are too sparse for them to follow at all.
#[inline(always)]
pub(super) fn fetch_block(b: &ContactBlock) {
    /// An array's address, length and element size.
    fn span<X>(a: &[X]) -> (*const u8, usize, usize) {
        (a.as_ptr().cast(), a.len(), std::mem::size_of::<X>())
    }
    let slots = [
        span(&b.offsets),
        span(&b.partner),
        span(&b.hist_t),
        span(&b.hist_r),
        span(&b.hist_m),
        span(&b.hist_n),
    ];
    let walls = [
        span(&b.wall_offsets),
        span(&b.wall_face),
        span(&b.wall_hist_t),
        span(&b.wall_hist_r),
        span(&b.wall_hist_m),
        span(&b.wall_hist_n),
    ];
    for (arrays, at_most) in [(slots, HEAD_LINES), (walls, WALL_LINES)] {
        for (base, len, size) in arrays {
            lines(base, len, size, &(0..(at_most * 64).div_ceil(size)));
        }
    }
}

/// Prefetches the cache lines of elements `r` (cut to `len`) of an array
/// at `base` of elements of `size` bytes.
#[inline(always)]
fn lines(base: *const u8, len: usize, size: usize, r: &Range<usize>) {
    let (lo, hi) = (r.start.min(len), r.end.min(len));
    if lo >= hi {
        return;
    }
    let (mut a, end) = ((base as usize + lo * size) & !63, base as usize + hi * size);
    while a < end {
        hint(a as *const i8);
        a += 64;
    }
}

/// One line's prefetch (into all cache levels).
#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn hint(p: *const i8) {
    // SAFETY: a prefetch reads nothing into the program and never faults;
    // the line holds an element of an array (`lines`).
    unsafe { std::arch::x86_64::_mm_prefetch::<{ std::arch::x86_64::_MM_HINT_T0 }>(p) };
}

/// No prefetch where the processor's is not wrapped here.
#[cfg(not(target_arch = "x86_64"))]
#[inline(always)]
fn hint(_p: *const i8) {}
