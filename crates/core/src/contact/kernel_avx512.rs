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
//! chunk's; each slot's spring and records, turned from lanes into pieces of
//! rows by permutes, are written by four masked stores, not scattered); the
//! order-dependent sums (each particle's force and torque,
//! the block's books, the largest overlap) are then added entry by entry in
//! slot order by scalar code, as the scalar kernel adds them, with each
//! particle's wall contacts after its particle contacts.
//! `tests/wide_kernel.rs` runs a dense frictional bed through both paths
//! and compares the states bit for bit.
//!
//! Measured on the bench bed (Sapphire Rapids, 1 thread, alternated with
//! the scalar build): about 15 % more particle-steps per CPU-second.
//! Valgrind (3.19) has no AVX-512 and hides it from the program, so
//! callgrind counts the scalar path only.
//!
//! `SOILPEN_SCALAR_KERNEL=1` in the environment (read once), or
//! [`set_wide_kernel`]`(false)`, makes every block take the scalar path.

mod rows;

use super::kernel::{note_overlap, store_sums, wall_contacts, BlockArgs, ClassParams, KernelState};
use super::{ContactStats, V3};
use crate::materials::PairParams;
use crate::neighbors::verlet::ContactBlock;
use std::arch::x86_64::*;
use std::sync::atomic::{AtomicU8, Ordering};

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
    (st, params, param_of, force, torque, flags): BlockArgs,
) {
    let p = &params[0];
    let n = st.position.len();
    let st = &KernelState {
        velocity: &st.velocity[..n],
        angular_velocity: &st.angular_velocity[..n],
        velocity_half: &st.velocity_half[..n],
        angular_velocity_half: &st.angular_velocity_half[..n],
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
    let (mut fi, mut ti) = (V3::zeros(), V3::zeros());
    // `l`: the particle whose sums are open; `o`: the owner cursor.
    let (mut l, mut o) = (0, 0);
    let single = (Some(p), params, param_of);
    let mut owner = [0u32; ROOM];
    let mut touching = Touching::default();
    let mut c0 = 0;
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
        // The apart slots' records and springs zeroed (the lanes write the
        // touching ones').
        let mut apart = !mask & (u64::MAX >> (CHUNK - m));
        while apart != 0 {
            let k = c0 + apart.trailing_zeros() as usize;
            (out[2 * k], out[2 * k + 1], hist[k]) = (V3::zeros(), V3::zeros(), V3::zeros());
            apart &= apart - 1;
        }
        for g in (0..ready).step_by(LANES) {
            // SAFETY: as above, and the touching slots are below `total`,
            // the length of `hist` (`3 total` fits an i32: asserted above)
            // and half that of `out`; `g + 8 ≤ ROOM` (`ready < ROOM`).
            unsafe { lanes8::<ENERGY>(st, (hist, out), &touching, g, &law, &mut r) };
        }
        // The touching slots in slot order: their books and sums, after the
        // wall contacts and the sums of every particle before their owner.
        // (The books in a copy `s` of `stats` that nothing borrows, so that
        // it can stay in registers.)
        let mut s = stats;
        for e in 0..ready {
            let i = touching.ii[e] as usize;
            while first + l < i {
                s = close::<ENERGY>(blk, l, st, single, (fi, ti, s), (force, torque), flags);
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
            note_overlap(stats, r.delta[e], r.r_min[e], i);
            fi += v(&r.force);
            ti += v(&r.t_i);
        }
        stats = s;
        touching.carry(ready);
        c0 += m;
    }
    while l < count {
        stats = close::<ENERGY>(blk, l, st, single, (fi, ti, stats), (force, torque), flags);
        (fi, ti) = (V3::zeros(), V3::zeros());
        l += 1;
    }
    blk.stats = stats;
    (blk.hist_t, blk.partner, blk.offsets) = (hist_t, partner_v, offsets_v);
}

/// Closes block particle `l`: its wall contacts (if any) added to its sums
/// `fi`, `ti` and the books `stats`, then the sums stored; returns the books.
#[inline(always)]
fn close<const ENERGY: bool>(
    blk: &mut ContactBlock,
    l: usize,
    st: &KernelState,
    single: ClassParams,
    (mut fi, mut ti, mut stats): (V3, V3, ContactStats),
    (force, torque): (&mut [V3], &mut [V3]),
    flags: (bool, bool),
) -> ContactStats {
    if blk.wall_offsets[l] != blk.wall_offsets[l + 1] {
        (fi, ti, stats) = walls::<ENERGY>(blk, l, st, single, (fi, ti, stats));
    }
    store_sums::<T, R>((fi, ti), (force, torque), l, flags);
    stats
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

/// The pair numbers the lanes read (one material pair), with the scalar
/// kernel's constant products (`2 E*`, `8 G*`) formed as it forms them.
struct Law {
    e2: f64,
    g8: f64,
    damping: f64,
    damping_tn: f64,
    friction: f64,
    dt: f64,
}

/// The touching slots of a chunk, compacted: slot, owner and partner, and
/// the geometry the triage found for them; the first entries are those
/// carried from the chunk before.
struct Touching {
    slot: [u32; ROOM],
    ii: [u32; ROOM],
    jj: [u32; ROOM],
    /// `x_i − x_j` by component.
    d: [[f64; ROOM]; 3],
    /// `d · d`.
    dist2: [f64; ROOM],
    /// The owner's radius.
    ri: [f64; ROOM],
    /// The partner's radius.
    rj: [f64; ROOM],
    len: usize,
}

impl Default for Touching {
    fn default() -> Self {
        let z = [0.0; ROOM];
        Self {
            slot: [0; ROOM],
            ii: [0; ROOM],
            jj: [0; ROOM],
            d: [z; 3],
            dist2: z,
            ri: z,
            rj: z,
            len: 0,
        }
    }
}

impl Touching {
    /// The slots of `mask` (bit `s`: slot `c0 + s`, owner `owner[s]`,
    /// partner `jj[s]`), in order, after the carried entries.
    #[inline(always)]
    fn collect(&mut self, mut mask: u64, c0: usize, owner: &[u32], jj: &[u32]) {
        let mut t = self.len;
        while mask != 0 {
            let s = mask.trailing_zeros() as usize;
            self.slot[t] = (c0 + s) as u32;
            self.ii[t] = owner[s];
            self.jj[t] = jj[s];
            t += 1;
            mask &= mask - 1;
        }
        self.len = t;
    }

    /// Entries `done..len` (fewer than eight) moved to the front, the
    /// evaluated ones before them dropped.
    #[inline(always)]
    fn carry(&mut self, done: usize) {
        let len = self.len;
        self.slot.copy_within(done..len, 0);
        self.ii.copy_within(done..len, 0);
        self.jj.copy_within(done..len, 0);
        for a in &mut self.d {
            a.copy_within(done..len, 0);
        }
        self.dist2.copy_within(done..len, 0);
        self.ri.copy_within(done..len, 0);
        self.rj.copy_within(done..len, 0);
        self.len = len - done;
    }
}

/// What the touching slots of a chunk give to the order-dependent sums,
/// entry by entry (vectors by component; the records and springs go
/// straight to the slots). The friction and damping terms that the scalar
/// kernel adds on one branch only are `+0` on the other.
struct Lanes {
    force: [[f64; ROOM]; 3],
    t_i: [[f64; ROOM]; 3],
    delta: [f64; ROOM],
    r_min: [f64; ROOM],
    energy_n: [f64; ROOM],
    damp_n: [f64; ROOM],
    /// `old_stored · ΔS_t/S_t`, taken from friction.
    change: [f64; ROOM],
    /// Sliding: the friction work (sticking: `+0`).
    work: [f64; ROOM],
    /// Sticking: the tangential damping work (sliding: `+0`).
    damp_t: [f64; ROOM],
    /// The stored tangential energy after the step.
    stored: [f64; ROOM],
}

impl Lanes {
    /// All entries zero.
    fn new() -> Self {
        let z3 = [[0.0; ROOM]; 3];
        let z = [0.0; ROOM];
        Self {
            force: z3,
            t_i: z3,
            delta: z,
            r_min: z,
            energy_n: z,
            damp_n: z,
            change: z,
            work: z,
            damp_t: z,
            stored: z,
        }
    }
}

#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
fn add(a: __m512d, b: __m512d) -> __m512d {
    _mm512_add_pd(a, b)
}

#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
fn sub(a: __m512d, b: __m512d) -> __m512d {
    _mm512_sub_pd(a, b)
}

#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
fn mul(a: __m512d, b: __m512d) -> __m512d {
    _mm512_mul_pd(a, b)
}

#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
fn div(a: __m512d, b: __m512d) -> __m512d {
    _mm512_div_pd(a, b)
}

#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
fn set(a: f64) -> __m512d {
    _mm512_set1_pd(a)
}

/// A vector per lane.
#[derive(Clone, Copy)]
struct W3 {
    x: __m512d,
    y: __m512d,
    z: __m512d,
}

#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
fn add3(a: W3, b: W3) -> W3 {
    W3 {
        x: _mm512_add_pd(a.x, b.x),
        y: _mm512_add_pd(a.y, b.y),
        z: _mm512_add_pd(a.z, b.z),
    }
}

#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
fn sub3(a: W3, b: W3) -> W3 {
    W3 {
        x: _mm512_sub_pd(a.x, b.x),
        y: _mm512_sub_pd(a.y, b.y),
        z: _mm512_sub_pd(a.z, b.z),
    }
}

/// `a * s` per component.
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
fn scale3(a: W3, s: __m512d) -> W3 {
    W3 {
        x: _mm512_mul_pd(a.x, s),
        y: _mm512_mul_pd(a.y, s),
        z: _mm512_mul_pd(a.z, s),
    }
}

/// `a / s` per component (a division, as nalgebra's, not a reciprocal).
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
fn div3(a: W3, s: __m512d) -> W3 {
    W3 {
        x: _mm512_div_pd(a.x, s),
        y: _mm512_div_pd(a.y, s),
        z: _mm512_div_pd(a.z, s),
    }
}

/// `-a` (the sign bit flipped, as scalar negation).
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
fn neg3(a: W3) -> W3 {
    W3 {
        x: neg(a.x),
        y: neg(a.y),
        z: neg(a.z),
    }
}

#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
fn neg(a: __m512d) -> __m512d {
    _mm512_xor_pd(a, _mm512_set1_pd(-0.0))
}

/// `(a.x b.x + a.y b.y) + a.z b.z`: nalgebra's order.
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
fn dot3(a: W3, b: W3) -> __m512d {
    let xy = _mm512_add_pd(_mm512_mul_pd(a.x, b.x), _mm512_mul_pd(a.y, b.y));
    _mm512_add_pd(xy, _mm512_mul_pd(a.z, b.z))
}

/// nalgebra's cross product, term for term.
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
fn cross3(a: W3, b: W3) -> W3 {
    W3 {
        x: sub(mul(a.y, b.z), mul(a.z, b.y)),
        y: sub(mul(a.z, b.x), mul(a.x, b.z)),
        z: sub(mul(a.x, b.y), mul(a.y, b.x)),
    }
}

/// `a` in the lanes of `mask`, else `b`.
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
fn select3(mask: __mmask8, a: W3, b: W3) -> W3 {
    W3 {
        x: _mm512_mask_blend_pd(mask, b.x, a.x),
        y: _mm512_mask_blend_pd(mask, b.y, a.y),
        z: _mm512_mask_blend_pd(mask, b.z, a.z),
    }
}

/// `a` in the lanes of `mask`, else +0.
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
fn keep3(mask: __mmask8, a: W3) -> W3 {
    W3 {
        x: _mm512_maskz_mov_pd(mask, a.x),
        y: _mm512_maskz_mov_pd(mask, a.y),
        z: _mm512_maskz_mov_pd(mask, a.z),
    }
}

/// The vectors `base[idx]` of the lanes of `valid` (others +0).
///
/// # Safety
/// AVX-512F; every valid lane's `idx` is `3 j` with `j < len` of the
/// non-empty V3 array at `base` (the lane reads `base[3j..3j + 3]`).
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
unsafe fn gather3(base: *const f64, idx3: __m256i, valid: __mmask8) -> W3 {
    let z = _mm512_setzero_pd();
    // SAFETY: the caller's contract; lanes off `valid` are not read.
    unsafe {
        W3 {
            x: _mm512_mask_i32gather_pd::<8>(z, valid, idx3, base),
            y: _mm512_mask_i32gather_pd::<8>(z, valid, idx3, base.add(1)),
            z: _mm512_mask_i32gather_pd::<8>(z, valid, idx3, base.add(2)),
        }
    }
}

/// The numbers `base[idx]` of the lanes of `valid` (others +0).
///
/// # Safety
/// AVX-512F; every valid lane's `idx` below the length of the array at `base`.
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
unsafe fn gather1(base: *const f64, idx: __m256i, valid: __mmask8) -> __m512d {
    // SAFETY: the caller's contract; lanes off `valid` are not read.
    unsafe { _mm512_mask_i32gather_pd::<8>(_mm512_setzero_pd(), valid, idx, base) }
}

/// Stores the lanes of `a` into `to[g..g + 8]`.
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
fn put(to: &mut [f64; ROOM], g: usize, a: __m512d) {
    let to = &mut to[g..g + LANES];
    // SAFETY: `to` holds eight f64; an unaligned store.
    unsafe { _mm512_storeu_pd(to.as_mut_ptr(), a) }
}

/// Stores the lanes of `a` into `to[c][g..g + 8]` by component.
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
fn put3(to: &mut [[f64; ROOM]; 3], g: usize, a: W3) {
    put(&mut to[0], g, a.x);
    put(&mut to[1], g, a.y);
    put(&mut to[2], g, a.z);
}

/// Bit `s` set where the spheres of slot `s` of a chunk (owner `owner[s]`,
/// partner `jj[s]`) touch: the scalar kernel's `!(dist2 >= rs²)`. The
/// geometry of the touching slots (`d`, `dist2`, `ri`, `rj`) goes to the
/// entries of `t` that [`Touching::collect`] gives them (slot order).
///
/// # Safety
/// The processor has AVX-512F, AVX-512DQ and AVX2; every owner and partner
/// index is below the length `n` of every particle array of `st`, `3 n`
/// fits an i32, and there are at most 64 of each.
#[target_feature(enable = "avx512f,avx512dq,avx2")]
unsafe fn triage(st: &KernelState, owner: &[u32], jj: &[u32], t: &mut Touching) -> u64 {
    let mut mask = 0u64;
    // The entry of the next touching slot (after those carried).
    let mut e = t.len;
    let x = st.position.as_ptr().cast::<f64>();
    let rad = st.radius.as_ptr();
    let n = st.position.len();
    let (mut ib, mut jb) = ([0u32; LANES], [0u32; LANES]);
    for g in (0..owner.len()).step_by(LANES) {
        let m = LANES.min(owner.len() - g);
        let valid = ((1u32 << m) - 1) as __mmask8;
        ib[..m].copy_from_slice(&owner[g..g + m]);
        jb[..m].copy_from_slice(&jj[g..g + m]);
        // SAFETY: the function's contract; lanes off `valid` are not
        // gathered; the window reads particles `i0..i0 + 8`, below n.
        let (mask8, d, dist2, ri, rj) = unsafe {
            let ii = _mm256_loadu_si256(ib.as_ptr().cast());
            let jv = _mm256_loadu_si256(jb.as_ptr().cast());
            let (i3, j3) = (times3(ii), times3(jv));
            // The owners, few and consecutive, from a window where they can.
            let i0 = ib[0] as usize;
            let (xi, ri) = if (ib[m - 1] as usize) - i0 < 5 && i0 + LANES <= n {
                let w = Window::new(i0, ii);
                (w.vectors(st.position), w.numbers(st.radius))
            } else {
                (gather3(x, i3, valid), gather1(rad, ii, valid))
            };
            let d = sub3(xi, gather3(x, j3, valid));
            let rj = gather1(rad, jv, valid);
            let rs = add(ri, rj);
            let dist2 = dot3(d, d);
            let mask8 = _mm512_mask_cmp_pd_mask::<_CMP_NGE_UQ>(valid, dist2, mul(rs, rs));
            (mask8, d, dist2, ri, rj)
        };
        // The touching lanes, compacted, to entries `e..` (eight stored:
        // the next group overwrites the spare ones; `e ≤ g + 7`, so
        // `e + 8 ≤ ROOM`).
        let pack = |to: &mut [f64; ROOM], a: __m512d| {
            put(to, e, _mm512_maskz_compress_pd(mask8, a));
        };
        pack(&mut t.d[0], d.x);
        pack(&mut t.d[1], d.y);
        pack(&mut t.d[2], d.z);
        pack(&mut t.dist2, dist2);
        pack(&mut t.ri, ri);
        pack(&mut t.rj, rj);
        e += mask8.count_ones() as usize;
        mask |= (mask8 as u64) << g;
    }
    mask
}

/// The entries `g..g + 8` of `a` in the lanes of `valid` (others +0).
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
fn get(a: &[f64; ROOM], g: usize, valid: __mmask8) -> __m512d {
    let a = &a[g..g + LANES];
    // SAFETY: `a` holds eight f64; an unaligned load.
    unsafe { _mm512_maskz_loadu_pd(valid, a.as_ptr()) }
}

/// `3 i` in each 32-bit lane.
#[inline]
#[target_feature(enable = "avx512f,avx512dq,avx2")]
fn times3(i: __m256i) -> __m256i {
    _mm256_add_epi32(i, _mm256_add_epi32(i, i))
}

/// Each lane's owner's velocity, spin, half-step velocity and spin, and
/// mass (its centre and radius come from the triage).
type Owners = (W3, W3, W3, W3, __m512d);

/// [`Owners`] by gathers (`i3`: three times the owner indices `ii`).
///
/// # Safety
/// AVX-512F/DQ and AVX2; every valid lane's owner below the length of every
/// particle array of `st`.
#[inline]
#[target_feature(enable = "avx512f,avx512dq,avx2")]
unsafe fn owners_gather(st: &KernelState, i3: __m256i, ii: __m256i, valid: __mmask8) -> Owners {
    let v3 = |a: &[V3]| a.as_ptr().cast::<f64>();
    // SAFETY: the caller's contract; lanes off `valid` are not read.
    unsafe {
        (
            gather3(v3(st.velocity), i3, valid),
            gather3(v3(st.angular_velocity), i3, valid),
            gather3(v3(st.velocity_half), i3, valid),
            gather3(v3(st.angular_velocity_half), i3, valid),
            gather1(st.mass.as_ptr(), ii, valid),
        )
    }
}

/// [`Owners`] of owners `i0..i0 + 5` (`ii`, any value in other lanes) from
/// the particles `i0..i0 + 8`, loaded whole, by permutes.
///
/// # Safety
/// AVX-512F/DQ and AVX2; `i0 + 8` at most the length of every particle
/// array of `st`.
#[inline]
#[target_feature(enable = "avx512f,avx512dq,avx2")]
unsafe fn owners_window(st: &KernelState, i0: usize, ii: __m256i) -> Owners {
    let w = Window::new(i0, ii);
    // SAFETY: the caller's contract.
    unsafe {
        (
            w.vectors(st.velocity),
            w.vectors(st.angular_velocity),
            w.vectors(st.velocity_half),
            w.vectors(st.angular_velocity_half),
            w.numbers(st.mass),
        )
    }
}

/// Particles `ii` (one per lane) of the eight from `i0`, read from two
/// loads (one for numbers) and a permute per component instead of a
/// gather: for lanes with `ii − i0 < 5` (any value in other lanes: theirs
/// is then some particle of the window).
#[derive(Clone, Copy)]
struct Window {
    i0: usize,
    /// `ii − i0`.
    rel: __m512i,
    /// `3 (ii − i0) + c`, per component `c`.
    rel3: [__m512i; 3],
}

impl Window {
    /// The window of particles `i0..i0 + 8` for the lanes' particles `ii`.
    #[inline]
    #[target_feature(enable = "avx512f,avx512dq,avx2")]
    fn new(i0: usize, ii: __m256i) -> Self {
        let rel = _mm512_cvtepu32_epi64(_mm256_sub_epi32(ii, _mm256_set1_epi32(i0 as i32)));
        let rel3 = _mm512_add_epi64(rel, _mm512_add_epi64(rel, rel));
        let (c1, c2) = (_mm512_set1_epi64(1), _mm512_set1_epi64(2));
        let rel3 = [rel3, _mm512_add_epi64(rel3, c1), _mm512_add_epi64(rel3, c2)];
        Self { i0, rel, rel3 }
    }

    /// The lanes' `a[ii]`.
    ///
    /// # Safety
    /// AVX-512F; `i0 + 8 ≤ a.len()` (the 16 f64 read, 5⅓ particles, lie
    /// within the window).
    #[inline]
    #[target_feature(enable = "avx512f,avx512dq,avx2")]
    unsafe fn vectors(&self, a: &[V3]) -> W3 {
        // SAFETY: the caller's contract.
        let (lo, hi) = unsafe {
            let p = a.as_ptr().add(self.i0).cast::<f64>();
            (_mm512_loadu_pd(p), _mm512_loadu_pd(p.add(LANES)))
        };
        W3 {
            x: _mm512_permutex2var_pd(lo, self.rel3[0], hi),
            y: _mm512_permutex2var_pd(lo, self.rel3[1], hi),
            z: _mm512_permutex2var_pd(lo, self.rel3[2], hi),
        }
    }

    /// The lanes' `a[ii]`.
    ///
    /// # Safety
    /// AVX-512F; `i0 + 8 ≤ a.len()`.
    #[inline]
    #[target_feature(enable = "avx512f,avx512dq,avx2")]
    unsafe fn numbers(&self, a: &[f64]) -> __m512d {
        // SAFETY: the caller's contract.
        let w = unsafe { _mm512_loadu_pd(a.as_ptr().add(self.i0)) };
        _mm512_permutexvar_pd(self.rel, w)
    }
}

/// The scalar kernel's [`super::kernel::pair_input`],
/// [`super::hertz_mindlin::Hertz::normal`] and
/// [`super::kernel::evaluate_with`] with
/// [`super::friction::coulomb_force_with`] for the touching slots
/// `g..g + 8` of `t` (fewer at its end): each slot `k`'s spring into
/// `hist[k]`, its records into `out[2k]` (the force) and `out[2k + 1]` (the
/// partner's torque), the terms of the sums into entries `g..` of `r`.
///
/// # Safety
/// The processor has AVX-512F, AVX-512DQ and AVX2; every owner and partner
/// index of `t` is below the length `n` of every particle array of `st`,
/// `3 n` and `3 hist.len()` fit an i32, every slot is below `hist.len()`,
/// `out.len() ≥ 2 hist.len()`, and `g + 8 ≤ ROOM`.
#[target_feature(enable = "avx512f,avx512dq,avx2")]
unsafe fn lanes8<const ENERGY: bool>(
    st: &KernelState,
    (hist, out): (&mut [V3], &mut [V3]),
    t: &Touching,
    g: usize,
    law: &Law,
    r: &mut Lanes,
) {
    let valid = ((1u32 << LANES.min(t.len - g)) - 1) as __mmask8;
    let zero = _mm512_setzero_pd();
    let half = set(0.5);
    let dt = set(law.dt);
    let load = |a: &[u32; ROOM]| {
        let a = &a[g..g + LANES];
        // SAFETY: eight u32 (an unaligned load).
        unsafe { _mm256_loadu_si256(a.as_ptr().cast()) }
    };
    let (ii, jj, kk) = (load(&t.ii), load(&t.jj), load(&t.slot));
    let (i3, j3, k3) = (times3(ii), times3(jj), times3(kk));
    let v3 = |a: &[V3]| a.as_ptr().cast::<f64>();
    let v3m = |a: &mut [V3]| a.as_mut_ptr().cast::<f64>();
    // The owners of a group are few and consecutive (slot order): within
    // eight particles of the first, their data come from two loads and a
    // permute per component instead of a gather.
    let (i0, i_last) = (
        t.ii[g] as usize,
        t.ii[g + LANES.min(t.len - g) - 1] as usize,
    );
    // SAFETY: the function's contract (indices below n and `hist.len()`);
    // lanes off `valid` are not gathered; the window loads read particles
    // `i0..i0 + 8` (16 f64 of a V3 array), below n.
    let own = unsafe {
        if i_last - i0 < 5 && i0 + LANES <= st.position.len() {
            owners_window(st, i0, ii)
        } else {
            owners_gather(st, i3, ii, valid)
        }
    };
    let (vi, wi, vhi, whi, mi) = own;
    // SAFETY: as above.
    let (vj, wj, vhj, whj, mj, h) = unsafe {
        (
            gather3(v3(st.velocity), j3, valid),
            gather3(v3(st.angular_velocity), j3, valid),
            gather3(v3(st.velocity_half), j3, valid),
            gather3(v3(st.angular_velocity_half), j3, valid),
            gather1(st.mass.as_ptr(), jj, valid),
            gather3(v3(hist), k3, valid),
        )
    };
    // Geometry (pair_input), as the triage formed it: `d = x_i − x_j`,
    // `dist2 = d · d`; every valid lane touches.
    let d = W3 {
        x: get(&t.d[0], g, valid),
        y: get(&t.d[1], g, valid),
        z: get(&t.d[2], g, valid),
    };
    let (dist2, ri, rj) = (
        get(&t.dist2, g, valid),
        get(&t.ri, g, valid),
        get(&t.rj, g, valid),
    );
    let rs = add(ri, rj);
    let dist = _mm512_sqrt_pd(dist2);
    let n = div3(d, dist);
    let delta = sub(rs, dist);
    let r_star = div(mul(ri, rj), rs);
    let m_star = div(mul(mi, mj), add(mi, mj));
    let a_i = sub(ri, mul(half, delta));
    let a_j = sub(rj, mul(half, delta));
    let v_rel = sub3(vi, vj);
    let v_half = sub3(vhi, vhj);
    // Hertz normal terms.
    let aux = _mm512_sqrt_pd(mul(r_star, delta));
    let s_n = mul(set(law.e2), aux);
    let f_el = mul(mul(set(2.0 / 3.0), s_n), delta);
    let eta_n = mul(set(law.damping), _mm512_sqrt_pd(mul(s_n, m_star)));
    let v_n = dot3(v_rel, n);
    // `f64::max(x, 0)` and `vmaxpd(x, 0)` agree but on x = −0 or NaN, which
    // a touching lane never holds (F_e > 0, δ > 0).
    let f_n = _mm512_max_pd(sub(f_el, mul(eta_n, v_n)), zero);
    let damp_n = mul(mul(sub(f_el, f_n), v_n), dt);
    // The springs' stiffness change (Hertz::stiffness_change).
    let growth = mul(neg(dot3(v_half, n)), dt);
    let ratio = div(_mm512_max_pd(sub(delta, growth), zero), delta);
    let s_change = sub(set(1.0), _mm512_sqrt_pd(ratio));
    // Slip velocities at the full and at the half step.
    let tangential = |v: W3, wa: W3, wb: W3| {
        let arm = add3(scale3(wa, a_i), scale3(wb, a_j));
        let v_c = sub3(v, cross3(arm, n));
        sub3(v_c, scale3(n, dot3(v_c, n)))
    };
    let v_t = tangential(v_rel, wi, wj);
    let v_t_half = tangential(v_half, whi, whj);
    let s_t = mul(set(law.g8), aux);
    let eta_t = mul(eta_n, set(law.damping_tn));
    // The spring rotated into the tangent plane (rotate_into_plane).
    let hn = dot3(h, n);
    let old2 = dot3(h, h);
    let flat = sub3(h, scale3(n, hn));
    let new2 = dot3(flat, flat);
    let grown = scale3(flat, _mm512_sqrt_pd(div(old2, new2)));
    let kept = select3(_mm512_cmp_pd_mask::<_CMP_GT_OQ>(new2, zero), grown, flat);
    let xi_t = select3(_mm512_cmp_pd_mask::<_CMP_NEQ_UQ>(hn, zero), kept, h);
    // Coulomb (coulomb_force_with).
    let old_stored = mul(mul(half, s_t), dot3(xi_t, xi_t));
    let change = mul(old_stored, s_change);
    let xi_t = add3(xi_t, scale3(v_t_half, dt));
    let trial = sub3(scale3(xi_t, neg(s_t)), scale3(v_t, eta_t));
    let t2 = dot3(trial, trial);
    let cap = mul(set(law.friction), f_n);
    let slide = _mm512_mask_cmp_pd_mask::<_CMP_GT_OQ>(valid, t2, mul(cap, cap));
    let damp_t = mul(mul(eta_t, dot3(v_t, v_t)), dt);
    let stored_k = if ENERGY {
        mul(mul(half, s_t), dot3(xi_t, xi_t))
    } else {
        zero
    };
    // The sliding branch, only where a lane slides.
    let (f_t, spring, work, stored) = if slide != 0 {
        // The divides and the root on the sliding lanes only: most groups
        // have one or two, whose operations fit in two lanes (the divider
        // takes a register's lanes in turn, so two lanes take a quarter of
        // the time of eight); the other lanes hold +0, which no blend
        // below takes.
        let narrow = Narrow::new(slide);
        let f_s = scale3(trial, narrow.div(cap, narrow.sqrt(t2)));
        let positive = _mm512_cmp_pd_mask::<_CMP_GT_OQ>(s_t, zero);
        let reset = keep3(positive, narrow.div3(neg3(f_s), s_t));
        let stored_s = mul(mul(half, s_t), dot3(reset, reset));
        let work = sub(mul(neg(dot3(f_s, v_t)), dt), sub(stored_s, old_stored));
        (
            select3(slide, f_s, trial),
            select3(slide, reset, xi_t),
            _mm512_maskz_mov_pd(slide, work),
            _mm512_mask_blend_pd(slide, stored_k, stored_s),
        )
    } else {
        (trial, xi_t, zero, stored_k)
    };
    let force = add3(scale3(n, f_n), f_t);
    let nxf = neg3(cross3(n, f_t));
    put3(&mut r.force, g, force);
    put3(&mut r.t_i, g, scale3(nxf, a_i));
    let (fours, twos) = rows::pieces6(force, scale3(nxf, a_j));
    let xy = rows::pieces3(spring);
    let (h, o) = (v3m(hist), out.as_mut_ptr().cast::<f64>());
    for q in 0..LANES.min(t.len - g) {
        let k = t.slot[g + q] as usize;
        let (j, odd) = (q % 4, q % 2);
        // SAFETY: the function's contract: slot k's spring is f64
        // `3k..3k + 3` of `hist`, its records `6k..6k + 6` of `out`; each
        // masked store writes some of those only (a lane l of a store at
        // `p` writes `p + l`); `k ≥ q` (slots increase), so every `p` lies
        // within the arrays.
        unsafe {
            let p = o.add(6 * k - 4 * odd);
            _mm512_mask_storeu_pd(p, 0x0f << (4 * odd), fours[q / 2]);
            _mm512_mask_storeu_pd(o.add(6 * k + 4 - 2 * j), 3 << (2 * j), twos[q / 4]);
            _mm512_mask_storeu_pd(h.add(3 * k - 2 * j), 3 << (2 * j), xy[q / 4]);
            _mm512_mask_storeu_pd(h.add(3 * k + 2 - q), 1 << q, spring.z);
        }
    }
    put(&mut r.delta, g, delta);
    put(&mut r.r_min, g, _mm512_min_pd(ri, rj));
    put(&mut r.damp_n, g, damp_n);
    put(&mut r.change, g, change);
    put(&mut r.work, g, work);
    put(&mut r.damp_t, g, _mm512_mask_blend_pd(slide, damp_t, zero));
    if ENERGY {
        put(&mut r.energy_n, g, mul(mul(set(0.4), f_el), delta));
        put(&mut r.stored, g, stored);
    }
}

/// Divides and roots in the lanes of a mask only (the rest +0): on the
/// first two lanes of an SSE register where the mask has at most two
/// (compressed there and expanded back), else on all eight. Each lane's
/// result is the correctly rounded one either way.
#[derive(Clone, Copy)]
struct Narrow {
    mask: __mmask8,
    /// At most two lanes in `mask`.
    two: bool,
}

impl Narrow {
    /// For the lanes of `mask`.
    #[inline]
    fn new(mask: __mmask8) -> Self {
        Self {
            mask,
            two: mask.count_ones() <= 2,
        }
    }

    /// The lanes of `mask` of `a`, compressed into the low two.
    #[inline]
    #[target_feature(enable = "avx512f,avx512dq")]
    fn low(&self, a: __m512d) -> __m128d {
        _mm512_castpd512_pd128(_mm512_maskz_compress_pd(self.mask, a))
    }

    /// The low two lanes of `a` back to the lanes of `mask` (others +0).
    #[inline]
    #[target_feature(enable = "avx512f,avx512dq")]
    fn back(&self, a: __m128d) -> __m512d {
        _mm512_maskz_expand_pd(self.mask, _mm512_zextpd128_pd512(a))
    }

    /// `a / b` in the lanes of `mask`.
    #[inline]
    #[target_feature(enable = "avx512f,avx512dq")]
    fn div(&self, a: __m512d, b: __m512d) -> __m512d {
        if self.two {
            self.back(_mm_div_pd(self.low(a), self.low(b)))
        } else {
            _mm512_maskz_div_pd(self.mask, a, b)
        }
    }

    /// `√a` in the lanes of `mask`.
    #[inline]
    #[target_feature(enable = "avx512f,avx512dq")]
    fn sqrt(&self, a: __m512d) -> __m512d {
        if self.two {
            self.back(_mm_sqrt_pd(self.low(a)))
        } else {
            _mm512_maskz_sqrt_pd(self.mask, a)
        }
    }

    /// `a / s` per component in the lanes of `mask`.
    #[inline]
    #[target_feature(enable = "avx512f,avx512dq")]
    fn div3(&self, a: W3, s: __m512d) -> W3 {
        if self.two {
            let s = self.low(s);
            W3 {
                x: self.back(_mm_div_pd(self.low(a.x), s)),
                y: self.back(_mm_div_pd(self.low(a.y), s)),
                z: self.back(_mm_div_pd(self.low(a.z), s)),
            }
        } else {
            W3 {
                x: _mm512_maskz_div_pd(self.mask, a.x, s),
                y: _mm512_maskz_div_pd(self.mask, a.y, s),
                z: _mm512_maskz_div_pd(self.mask, a.z, s),
            }
        }
    }
}
