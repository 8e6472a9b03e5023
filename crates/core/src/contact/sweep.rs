//! The fused pass of a scene's single law class: the blocks are cut into
//! one contiguous range per thread (at equal measured cost:
//! [`super::balance`]), and each range is swept in block order —
//! the block's contacts, their partner shares added straight into the
//! partners' sums where no other range writes them (from block `free` on),
//! else gathered from the records (where all of a block's shares come from
//! its own range, right after it, while they are in cache), then, in `open_pass`,
//! the step's closing kick and the next step's opening kick and drift of the
//! block while its particles are in cache: one pass over the particle arrays
//! per step instead of two. Bit-identical to the passes run one after the
//! other (each particle's operations are the same, in the same order).
//!
//! **Shared access.** Block b's kernel reads the particles of blocks
//! `b..=reach[b]` ([`ContactLists::reach`]: partners follow their owners).
//! A block is kicked and drifted inside the pass only when nothing still to
//! be computed reads it: later blocks of its own range read later particles
//! only, and the ranges below read at most up to the largest `reach` of
//! their blocks. The other blocks (a range's first few) are kicked and
//! drifted after the pass. So no particle is read while it is written; but
//! the kernel's state spans all particles (its indices are global), so the
//! five arrays the opening writes are [`Column`]s in it (each element
//! borrowed alone, for its read, never a slice over blocks being written),
//! and the state's columns and the opening's block slices are made here
//! from the same raw pointers.

use super::balance::{note, Balance};
use super::column::Column;
use super::kernel::{compute_block, gather_into, KernelState, Store};
use super::prefetch::fetch_block;
use super::{NormalLaw, RollingMode, TangentialMode, V3};
use crate::integrate::{open_block, OpenBlock, OpenReport};
use crate::materials::PairParams;
use crate::neighbors::verlet::ContactLists;
use crate::neighbors::BLOCK;
use crate::particles::ParticleStore;
use crate::walls::WallFace;
use rayon::prelude::*;
use std::marker::PhantomData;
use std::sync::OnceLock;
use std::time::Instant;

/// What the next step's opening needs besides the particle store.
#[derive(Debug, Clone, Copy)]
pub struct OpenArgs<'a> {
    /// Positions at the last rebuild (the drift's report measures from them).
    pub at_rebuild: &'a [V3],
    /// Gravity \[m/s²\].
    pub gravity: V3,
    /// Whether the spins are integrated.
    pub rotation: bool,
}

/// The scene data of the kernel besides the particles.
#[derive(Debug, Clone, Copy)]
pub struct SceneArgs<'a> {
    /// Wall faces.
    pub faces: &'a [WallFace],
    /// Material of each face.
    pub face_material: &'a [u32],
    /// Number of materials.
    pub n_materials: usize,
    /// Time step \[s\].
    pub dt: f64,
    /// The first step after assembly ([`KernelState::opening_only`]).
    pub first: bool,
}

/// A class's parameters and lists, as [`pass`] takes them.
pub(super) struct ClassData<'a> {
    pub lists: &'a mut ContactLists,
    pub params: &'a [PairParams],
    pub param_of: &'a [u32],
    /// Per block: gathered in the pass.
    pub gathered: &'a mut Vec<bool>,
    /// Where the pass cuts the blocks into ranges.
    pub balance: &'a mut Balance,
}

impl ClassData<'_> {
    /// The same data, borrowed for a shorter while.
    fn reborrow(&mut self) -> ClassData<'_> {
        ClassData {
            lists: &mut *self.lists,
            params: self.params,
            param_of: self.param_of,
            gathered: &mut *self.gathered,
            balance: &mut *self.balance,
        }
    }
}

/// The sweep of [`super::kernel::ContactClass::compute_fused`]: block sums
/// written into `force` (and `torque` with `write_torque`); the particles
/// from a range's block `free` on take their partner shares straight, the
/// blocks before it are gathered in the pass where their range holds all
/// their shares (else after it); with `open`, each block is kicked and
/// drifted where nothing left to compute reads it. Returns whether it ran
/// in more than one range (and so was timed: [`Balance::timing`]).
pub(super) fn pass<L: NormalLaw, T: TangentialMode, R: RollingMode>(
    c: ClassData,
    st: &KernelState,
    (force, torque): (&mut [V3], &mut [V3]),
    write_torque: bool,
    chunks: usize,
    open: Option<&Opener>,
) -> bool {
    let ClassData {
        lists,
        params,
        param_of,
        gathered,
        balance,
    } = c;
    let stride = lists.layout.stride();
    let ContactLists {
        blocks,
        out,
        rev_offsets,
        rev,
        gather_from,
        reach,
        ..
    } = lists;
    let nb = blocks.len();
    let chunks = chunks.clamp(1, nb.max(1));
    gathered.clear();
    gathered.resize(nb, false);
    // Cut blocks, records, flags, estimates and particle arrays (torque as
    // long as force) at the same places.
    let cuts = balance.cuts(nb, chunks);
    let mut pieces = Vec::with_capacity(chunks);
    let (mut blk_rest, mut out_rest) = (&mut blocks[..], &mut out[..]);
    let (mut f_rest, mut t_rest) = (&mut force[..], &mut torque[..]);
    let mut g_rest = &mut gathered[..];
    let mut c_rest = balance.estimates();
    for w in cuts.windows(2) {
        let (lo, hi) = (w[0], w[1]);
        let (b, bt) = blk_rest.split_at_mut(hi - lo);
        let records: usize = b.iter().map(|k| k.partner.len()).sum();
        let (o, ot) = out_rest.split_at_mut(records * stride);
        let np = (hi * BLOCK).min(f_rest.len() + lo * BLOCK) - lo * BLOCK;
        let (f, ft) = f_rest.split_at_mut(np);
        let (t, tt) = t_rest.split_at_mut(np);
        let (g, gt) = g_rest.split_at_mut(hi - lo);
        let (c, ct) = c_rest.split_at_mut(hi - lo);
        pieces.push((lo, b, o, (f, t), g, c));
        (blk_rest, out_rest, f_rest, t_rest, g_rest, c_rest) = (bt, ot, ft, tt, gt, ct);
    }
    // Each block's time is measured where there are ranges to balance.
    let timed = chunks > 1;
    let (rev_offsets, rev, gather_from) = (&rev_offsets[..], &rev[..], &gather_from[..]);
    let reach = &reach[..];
    let started = timed.then(Instant::now);
    let ranges: Vec<f64> = pieces
        .into_par_iter()
        .map(|(lo, blks, out, (force, torque), gathered, cost)| {
            // The first block of this range that no lower range reads.
            let free = reach[..lo].iter().max().map_or(0, |&r| r as usize + 1);
            let base = blks.first().map_or(0, |k| k.out_start * stride);
            let mut at = 0;
            let mut clock = timed.then(Instant::now);
            let range_start = clock;
            for l in 0..blks.len() {
                if let Some(next) = blks.get(l + 1) {
                    fetch_block(next);
                }
                let blk = &mut blks[l];
                let b = lo + l;
                let len = blk.partner.len() * stride;
                let p0 = l * BLOCK;
                let p1 = (p0 + BLOCK).min(force.len());
                // The sums from the block on, to the range's end: the
                // particles from block `free` on take their shares straight.
                let store = Store {
                    write: (true, write_torque),
                    direct: free * BLOCK,
                    first: blk.first,
                    records: st.records,
                };
                let args = (
                    st,
                    params,
                    param_of,
                    &mut force[p0..],
                    &mut torque[p0..],
                    store,
                );
                let o = &mut out[at..at + len];
                if st.energy {
                    compute_block::<L, T, R, true>(blk, o, args);
                } else {
                    compute_block::<L, T, R, false>(blk, o, args);
                }
                at += len;
                if b >= free || gather_from[b] as usize >= lo {
                    if b < free {
                        let (f, t) = (&mut force[p0..p1], &mut torque[p0..p1]);
                        gather_into::<T, R>((rev_offsets, rev), &out[..at], base, b, f, t);
                    }
                    gathered[l] = true;
                    if let Some(o) = open.filter(|_| b >= free) {
                        // SAFETY: block b's forces are complete (gathered;
                        // one class); this range reads only blocks after b
                        // from here on, the ranges below read blocks up to
                        // `free − 1` only, and the ranges above none below
                        // their own first block; b is opened only here.
                        unsafe { o.open(b, &mut force[p0..p1], &mut torque[p0..p1]) };
                    }
                }
                if let Some(t0) = clock {
                    let now = Instant::now();
                    note(&mut cost[l], now - t0);
                    clock = Some(now);
                }
            }
            match (range_start, clock) {
                (Some(a), Some(b)) => (b - a).as_secs_f64(),
                _ => 0.0,
            }
        })
        .collect();
    if let Some(t0) = started {
        balance.timing.add_pass(&ranges, t0.elapsed().as_secs_f64());
    }
    timed
}

/// Contact forces at the current positions fused with the step's closing
/// kick and the next step's opening kick and drift ([`open_block`] with
/// the closing kick folded in), block by block; the blocks the pass cannot
/// open (see the module docs) follow it. Returns the opening's report, as
/// [`crate::integrate::kick_drift`] with `close` would.
///
/// For a scene whose only contact forces are this class's, whose torques
/// (with `rotation`) all come from it. `p.force`/`p.torque` are written.
pub(super) fn open_pass<L: NormalLaw, T: TangentialMode, R: RollingMode>(
    mut c: ClassData,
    p: &mut ParticleStore,
    scene: SceneArgs,
    open: OpenArgs,
    chunks: usize,
) -> OpenReport {
    let n = p.position.len();
    let (mut force, mut torque) = (std::mem::take(&mut p.force), std::mem::take(&mut p.torque));
    let ParticleStore {
        position,
        velocity,
        angular_velocity,
        velocity_pred,
        angular_velocity_pred,
        radius,
        mass,
        inv_mass,
        inv_inertia,
        material,
        active,
        ..
    } = p;
    for len in [
        velocity.len(),
        angular_velocity.len(),
        velocity_pred.len(),
        angular_velocity_pred.len(),
        force.len(),
        torque.len(),
        open.at_rebuild.len(),
    ] {
        assert_eq!(len, n, "particle arrays of unequal length");
    }
    let opener = Opener {
        x: position.as_mut_ptr(),
        v: velocity.as_mut_ptr(),
        w: angular_velocity.as_mut_ptr(),
        vp: velocity_pred.as_mut_ptr(),
        wp: angular_velocity_pred.as_mut_ptr(),
        n,
        im: inv_mass,
        ii: inv_inertia,
        a: active,
        x0: open.at_rebuild,
        g: open.gravity,
        dt: scene.dt,
        rotation: open.rotation,
        reports: (0..n.div_ceil(BLOCK)).map(|_| OnceLock::new()).collect(),
        _arrays: PhantomData,
    };
    let write_torque = c.lists.layout.torque;
    let timed = {
        // SAFETY: the five arrays are borrowed mutably by `p` for this
        // function and are `n` long; while `st` lives they are written only
        // through `opener`, for blocks that the kernel no longer reads
        // (module docs); the columns borrow no element that is written.
        let moving = [opener.x, opener.v, opener.w, opener.vp, opener.wp]
            .map(|a| unsafe { Column::from_raw(a, n) });
        let st = KernelState::new(moving, (radius, mass, inv_inertia, material), scene, false);
        let forces = (&mut force[..], &mut torque[..]);
        pass::<L, T, R>(
            c.reborrow(),
            &st,
            forces,
            write_torque,
            chunks,
            Some(&opener),
        )
    };
    let (l, gathered) = (&*c.lists, &*c.gathered);
    let after = timed.then(Instant::now);
    force
        .par_chunks_mut(BLOCK)
        .zip(torque.par_chunks_mut(BLOCK))
        .enumerate()
        .for_each(|(b, (f, t))| {
            if opener.reports[b].get().is_some() {
                return;
            }
            if !gathered[b] {
                gather_into::<T, R>((&l.rev_offsets, &l.rev), &l.out, 0, b, f, t);
            }
            // SAFETY: the pass is over and its kernel state gone; this task
            // alone holds block b, which the pass did not open.
            unsafe { opener.open(b, f, t) };
        });
    if let Some(t0) = after {
        c.balance.timing.after += t0.elapsed().as_secs_f64();
        c.balance.timing.openings += 1;
    }
    (p.force, p.torque) = (force, torque);
    opener.report()
}

/// The opening of blocks in place, through raw pointers to the five arrays
/// it writes (position, velocity, spin and their predictions), which the
/// kernel's state reads at the same time (module docs).
pub(super) struct Opener<'a> {
    x: *mut V3,
    v: *mut V3,
    w: *mut V3,
    vp: *mut V3,
    wp: *mut V3,
    n: usize,
    im: &'a [f64],
    ii: &'a [f64],
    a: &'a [bool],
    x0: &'a [V3],
    g: V3,
    dt: f64,
    rotation: bool,
    /// Per block: its opening's report, once opened.
    reports: Vec<OnceLock<OpenReport>>,
    _arrays: PhantomData<&'a mut [V3]>,
}

// SAFETY: the pointers are dereferenced only in `open`, for one block at a
// time, each block once (its callers' contract).
unsafe impl Sync for Opener<'_> {}

impl Opener<'_> {
    /// Kicks (closing and opening) and drifts block `b` with its complete
    /// forces `f`, torques `t`.
    ///
    /// # Safety
    /// Nothing reads or writes block b's particles in the five arrays while
    /// this runs or later in the pass, and each block is opened once.
    unsafe fn open(&self, b: usize, f: &mut [V3], t: &mut [V3]) {
        let (s, e) = (b * BLOCK, ((b + 1) * BLOCK).min(self.n));
        assert!(s < e, "block {b} beyond the particles");
        // SAFETY: `s..e` lies within the arrays (each `n` long), and the
        // caller guarantees exclusive access to it.
        let part = |p: *mut V3| unsafe { std::slice::from_raw_parts_mut(p.add(s), e - s) };
        let blk = OpenBlock {
            x: part(self.x),
            v: part(self.v),
            w: part(self.w),
            vp: part(self.vp),
            wp: part(self.wp),
            f,
            t,
            im: &self.im[s..e],
            ii: &self.ii[s..e],
            a: &self.a[s..e],
            x0: &self.x0[s..e],
        };
        let r = open_block(blk, self.g, self.dt, b, (self.rotation, true));
        assert!(self.reports[b].set(r).is_ok(), "block {b} opened twice");
    }

    /// The report of all blocks' openings (each block opened).
    fn report(&self) -> OpenReport {
        self.reports
            .iter()
            .filter_map(OnceLock::get)
            .fold(OpenReport::default(), |a, &b| OpenReport::merge(a, b))
            .distances()
    }
}
