//! Eight contacts at once: the particle–particle contacts of the law class
//! Hertz–Mindlin + Coulomb friction + no rolling resistance (the commonest,
//! and the benchmark's) in the eight f64 lanes of an AVX-512 register,
//! chosen at run time on processors that have AVX-512F/DQ; other processors,
//! other classes, wall contacts and multi-material scenes run the scalar
//! kernel ([`super::kernel`]).
//!
//! Bit-identical to the scalar kernel, lane by lane: every lane does the
//! scalar kernel's IEEE operations in its order (nalgebra's `dot` is
//! `(x x' + y y') + z z'`, its `cross` term for term, `V3 * s` and `V3 / s`
//! per component; no fused multiply–add, which rustc never forms by itself
//! and this module never asks for), and `vsqrtpd`/`vdivpd` round correctly
//! as `sqrtsd`/`divsd` do. The scalar kernel's branches are masks here: both
//! sides are computed and blended (the sliding side only where a lane
//! slides, its divides and root on the two lanes of an SSE register where
//! no more than two slide). Per chunk of 64 slots of a block, a first pass finds the pairs
//! that touch (eight slots per test) and hands on their geometry, and the
//! touching slots, compacted, are evaluated eight at a time (each lane with
//! its own owner and partner; fewer than eight left wait for the next
//! chunk's; each slot's spring and, where someone reads them, its records,
//! turned from lanes into pieces of rows by permutes, are written by masked
//! stores, not scattered); the order-dependent sums (each particle's force
//! and torque, the block's books) are then added entry by entry in slot
//! order by scalar code, as the scalar kernel adds them, with each
//! particle's wall contacts after its particle contacts; the largest
//! overlap is kept per group in the lanes and merged with the walls' in
//! the scalar kernel's order at the block's end (`lanes::Peak`).
//! `tests/wide_kernel.rs` runs a dense frictional bed through both paths
//! and compares the states bit for bit.
//!
//! The stages, a file each, in the order a chunk meets them: here the
//! switch and the per-block driver ([`compute_block`]); `triage.rs`, which
//! slots touch and their geometry, compacted; `window.rs`, the owners'
//! data of a group of lanes; `lanes.rs`, the law in eight lanes; `rows.rs`,
//! the lanes turned into pieces of the slots' rows for the stores;
//! `drain.rs`, the scalar end: the lanes' terms added in slot order, each
//! particle closed (wall contacts, sums stored); `wide.rs`, the lane
//! operations they all use.
//!
//! Measured on the bench bed (Sapphire Rapids, 1 thread, alternated with
//! the scalar build): about 15 % more particle-steps per CPU-second.
//! Valgrind (3.19) has no AVX-512 and hides it from the program, so
//! callgrind counts the scalar path only.
//!
//! `SOILPEN_SCALAR_KERNEL=1` in the environment (read once), or
//! [`set_wide_kernel`]`(false)`, makes every block take the scalar path.

mod drain;
mod lanes;
mod rows;
mod triage;
mod wide;
mod window;

use super::kernel::{BlockArgs, KernelState};
use super::prefetch::{fetch_slots, Ahead};
use super::{ContactStats, V3};
use crate::materials::PairParams;
use crate::neighbors::verlet::ContactBlock;
use drain::{close, drain};
use lanes::{lanes8, Lanes, Law, Peak};
use std::sync::atomic::{AtomicU8, Ordering};
use triage::{triage, Touching};

/// The wide path's state: 0 not decided yet, 1 on, 2 off.
static WIDE: AtomicU8 = AtomicU8::new(0);

/// The law class this kernel evaluates.
type L = super::hertz_mindlin::Hertz;
/// Its tangential mode.
type T = super::friction::Coulomb;
/// Its rolling mode.
type R = super::rolling::NoRolling;

/// The slots of one group: the lanes of a register.
const LANES: usize = 8;

// A V3 is three contiguous f64 (the gathers below index it as such).
const _: () = assert!(std::mem::size_of::<V3>() == 3 * std::mem::size_of::<f64>());

/// Whether the AVX-512 kernel runs: the processor has AVX-512F and DQ and
/// it is not switched off (environment `SOILPEN_SCALAR_KERNEL=1` or
/// [`set_wide_kernel`]). Decided once, then one relaxed load per block.
pub fn wide_kernel_active() -> bool {
    match WIDE.load(Ordering::Relaxed) {
        1 => true,
        2 => false,
        _ => {
            let off = std::env::var_os("SOILPEN_SCALAR_KERNEL").is_some_and(|v| v == "1");
            let v = if !off && detected() { 1 } else { 2 };
            // A `set_wide_kernel` made meanwhile on another thread wins.
            match WIDE.compare_exchange(0, v, Ordering::Relaxed, Ordering::Relaxed) {
                Ok(_) => v == 1,
                Err(now) => now == 1,
            }
        }
    }
}

/// Switches the AVX-512 kernel on (where the processor has it) or off, for
/// every simulation of the process, overriding `SOILPEN_SCALAR_KERNEL`: the
/// results are the same bit for bit, only the speed differs (for
/// comparisons and tests). The switch is read per block, so a change takes
/// effect within the current step of a running simulation.
pub fn set_wide_kernel(enabled: bool) {
    let on = enabled && detected();
    WIDE.store(if on { 1 } else { 2 }, Ordering::Relaxed);
}

/// AVX-512F and DQ (and the AVX2 they extend) on this processor.
fn detected() -> bool {
    is_x86_feature_detected!("avx512f")
        && is_x86_feature_detected!("avx512dq")
        && is_x86_feature_detected!("avx2")
}

/// Whether block `blk` can take the wide path: one material pair (the
/// lanes broadcast its numbers) and indices that fit the 32-bit gather
/// offsets (`3 n < 2³¹`).
pub(super) fn applies(params: &[PairParams], n: usize) -> bool {
    params.len() == 1 && n <= (i32::MAX as usize) / 3 && wide_kernel_active()
}

/// The slots triaged at once (a bit mask of them), then evaluated eight
/// touching ones at a time.
const CHUNK: usize = 64;

/// The entries of the per-chunk arrays: a chunk's touching slots after the
/// fewer than eight carried from the chunk before (a group is always
/// loaded and stored whole).
const ROOM: usize = CHUNK + LANES;

/// The block kernel of `<Hertz, Coulomb, NoRolling>` on the wide path: the
/// same sums, records, histories and stats as the scalar block kernel, bit
/// for bit. Only where [`applies`] said so.
///
/// Per chunk of slots: which pairs touch (eight slots per test, with their
/// geometry), the apart slots' records and springs zeroed, the touching
/// slots compacted and evaluated eight at a time (a rest of fewer than
/// eight with the next chunk's; the lanes store their records and springs),
/// then the touching slots in order add their terms; each particle's wall
/// contacts follow its last slot.
pub(super) fn compute_block<const ENERGY: bool>(
    blk: &mut ContactBlock,
    out: &mut [V3],
    (st, params, param_of, force, torque, store): BlockArgs,
) {
    let p = &params[0];
    let n = st.particles();
    let st = &KernelState {
        radius: &st.radius[..n],
        mass: &st.mass[..n],
        ..*st
    };
    let (first, count) = (blk.first, blk.count);
    // Owners and partners are indices below n: checked here (owners, once
    // per block) and per chunk (partners), as the gathers do not check.
    // (Before the slot arrays leave the block: a failed check leaves it whole.)
    assert!(first + count <= n, "block beyond the particles");
    let total = blk.offsets[count] as usize;
    // The spring gathers index the slots as f64 triples in 32 bits.
    assert!(total <= i32::MAX as usize / 3, "too many slots in a block");
    // The slot arrays are taken out of the block while its wall contacts
    // (which borrow the block) are evaluated, and put back at the end.
    let (mut hist_t, partner_v, offsets_v) = (
        std::mem::take(&mut blk.hist_t),
        std::mem::take(&mut blk.partner),
        std::mem::take(&mut blk.offsets),
    );
    let offsets = &offsets_v[..count + 1];
    let hist = &mut hist_t[..total];
    let out = &mut out[..2 * total];
    let partner = &partner_v[..total];
    let law = Law {
        e2: 2.0 * p.e_star,
        g8: 8.0 * p.g_star,
        damping: p.damping,
        damping_tn: p.damping_tn,
        friction: p.friction,
        dt: st.dt,
    };
    let mut r = Lanes::new();
    let mut stats = ContactStats::default();
    // The particle contacts' largest overlap (the walls' is in `stats`).
    let mut peak = Peak::default();
    let (mut fi, mut ti) = (V3::zeros(), V3::zeros());
    // `l`: the particle whose sums are open; `o`: the owner cursor.
    let (mut l, mut o) = (0, 0);
    let single = (Some(p), params, param_of);
    let mut owner = [0u32; ROOM];
    let mut touching = Touching::default();
    let mut c0 = 0;
    let mut ahead = Ahead::default();
    while c0 < total {
        let m = CHUNK.min(total - c0);
        // The owners of the chunk's slots, particle by particle (eight at
        // once: the next particle overwrites what lies past the last one's
        // slots); `o` ends at the particle of the chunk's last slot.
        loop {
            let s0 = (offsets[o] as usize).max(c0) - c0;
            let s1 = (offsets[o + 1] as usize).min(c0 + m) - c0;
            let i = (first + o) as u32;
            if s1 - s0 <= LANES {
                owner[s0..s0 + LANES].copy_from_slice(&[i; LANES]);
            } else {
                owner[s0..s1].fill(i);
            }
            if offsets[o + 1] as usize >= c0 + m {
                break;
            }
            o += 1;
        }
        let jj = &partner[c0..c0 + m];
        let j_max = jj.iter().fold(0, |a, &j| a.max(j));
        assert!((j_max as usize) < n, "partner beyond the particles");
        ahead.past(j_max as usize, st, (&*force, &*torque, store.first));
        fetch_slots(hist, c0 + m..c0 + m + CHUNK);
        // SAFETY: `applies` found AVX-512F/DQ and AVX2 on this processor;
        // the owners and partners of the chunk are below n, the length of
        // every particle array of `st` (the asserts above), `3 n` fits an
        // i32 (`applies`), at most CHUNK of them.
        let mask = unsafe { triage(st, &owner[..m], jj, &mut touching) };
        touching.collect(mask, c0, &owner[..m], jj);
        // Whole groups only, but at the block's end: the rest waits for
        // the next chunk's touching slots.
        let ready = if c0 + m == total {
            touching.len
        } else {
            touching.len - touching.len % LANES
        };
        // The apart slots' springs zeroed, and their records where someone
        // reads them (the lanes write the touching ones').
        let mut apart = !mask & (u64::MAX >> (CHUNK - m));
        while apart != 0 {
            let k = c0 + apart.trailing_zeros() as usize;
            hist[k] = V3::zeros();
            if store.writes_record(partner[k] as usize, force.len()) {
                (out[2 * k], out[2 * k + 1]) = (V3::zeros(), V3::zeros());
            }
            apart &= apart - 1;
        }
        for g in (0..ready).step_by(LANES) {
            // SAFETY: as above, and the touching slots are below `total`,
            // the length of `hist` (`3 total` fits an i32: asserted above)
            // and half that of `out`; `g + 8 ≤ ROOM` (`ready < ROOM`).
            let sums = (store, force.len());
            let terms = (&mut r, &mut peak);
            unsafe { lanes8::<ENERGY>(st, (hist, out), &touching, g, &law, sums, terms) };
        }
        // The touching slots in slot order: their books and sums, after the
        // wall contacts and the sums of every particle before their owner.
        let terms = (&touching, &r, ready);
        let open = (l, fi, ti, stats);
        (l, fi, ti, stats) = drain::<ENERGY>(blk, st, single, terms, open, (force, torque), store);
        touching.carry(ready);
        c0 += m;
    }
    while l < count {
        stats = close::<ENERGY>(blk, l, st, single, (fi, ti, stats), (force, torque), store);
        (fi, ti) = (V3::zeros(), V3::zeros());
        l += 1;
    }
    peak.merge_into(&mut stats);
    blk.stats = stats;
    (blk.hist_t, blk.partner, blk.offsets) = (hist_t, partner_v, offsets_v);
}
