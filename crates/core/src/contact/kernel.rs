//! The force kernel: one monomorphised function per law class, run in parallel
//! over blocks of particles, then a gather in a fixed order.
//!
//! Determinism: block `b` (particles `b·BLOCK..`) is always evaluated by one
//! task, which sums each particle's own contacts in slot order and writes the
//! partner's share into per-contact slots; the gather then sums, for every
//! particle, the slots where it is the partner, in (block, slot) order, and
//! adds its own sum (`Store`). In the fused pass a particle whose sharers
//! all run in its own thread's range takes the same shares straight, in the
//! same order ([`super::sweep`]), and the records of its shares, which no
//! one reads, are not written (unless crushing reads them all:
//! [`Store::writes_record`]). No float atomics, no reduction whose
//! order depends on the thread count: the result is bit-identical on 1, 2
//! or 64 threads.

use super::balance::{Balance, PassTiming};
use super::column::Column;
use super::friction::coulomb_force_with;
use super::prefetch::Ahead;
use super::rolling::{book_last_work, last_spin};
use super::sweep::{open_pass, pass, ClassData, OpenArgs, SceneArgs};
use super::{ContactStats, NormalLaw, RollingMode, TangentialMode, V3};
use crate::integrate::OpenReport;
use crate::materials::{LawClass, PairParams};
use crate::neighbors::verlet::{ContactBlock, ContactLists, SlotLayout};
use crate::neighbors::BLOCK;
use crate::particles::ParticleStore;
use crate::walls::WallFace;
use rayon::prelude::*;
use std::marker::PhantomData;

/// Read-only particle and wall state the kernel needs (internal order).
/// The arrays that the fused pass writes as it goes are [`Column`]s.
pub struct KernelState<'a> {
    /// Centres \[m\].
    pub position: Column<'a, V3>,
    /// Predicted full-step velocities \[m/s\].
    pub velocity: Column<'a, V3>,
    /// Predicted full-step angular velocities \[rad/s\].
    pub angular_velocity: Column<'a, V3>,
    /// Half-step velocities: `(x_{n+1} − x_n)/dt`, the spring increments \[m/s\].
    pub velocity_half: Column<'a, V3>,
    /// Half-step angular velocities \[rad/s\].
    pub angular_velocity_half: Column<'a, V3>,
    /// Radii \[m\].
    pub radius: &'a [f64],
    /// Masses \[kg\].
    pub mass: &'a [f64],
    /// Inverse moments of inertia.
    pub inv_inertia: &'a [f64],
    /// Material indices.
    pub material: &'a [u32],
    /// Wall faces.
    pub faces: &'a [WallFace],
    /// Face materials.
    pub face_material: &'a [u32],
    /// Number of materials.
    pub n_materials: usize,
    /// Time step \[s\].
    pub dt: f64,
    /// Whether to sum the elastic energy (`ContactStats::elastic`) this step;
    /// without it that sum is left incomplete (dissipation is always booked).
    pub energy: bool,
    /// The first step after assembly: the last evaluation's torques had the
    /// opening half kick only ([`super::rolling::last_spin`]).
    pub opening_only: bool,
    /// Every contact's record is written, for a reader after the pass
    /// (crushing's largest contact force); else only those that the
    /// gather reads ([`Store::writes_record`]).
    pub records: bool,
}

impl<'a> KernelState<'a> {
    /// The state of particles whose store arrays are, in the store's order,
    /// `[position, velocity, angular_velocity, velocity_pred,
    /// angular_velocity_pred]` (the half-step and the predicted velocities
    /// and spins) and `(radius, mass, inv_inertia, material)`, in `scene`;
    /// with `energy`, the elastic energy is summed.
    pub(crate) fn new(
        [x, v, w, vp, wp]: [Column<'a, V3>; 5],
        (radius, mass, inv_inertia, material): (&'a [f64], &'a [f64], &'a [f64], &'a [u32]),
        scene: SceneArgs<'a>,
        energy: bool,
    ) -> Self {
        Self {
            position: x,
            velocity: vp,
            angular_velocity: wp,
            velocity_half: v,
            angular_velocity_half: w,
            radius,
            mass,
            inv_inertia,
            material,
            faces: scene.faces,
            face_material: scene.face_material,
            n_materials: scene.n_materials,
            dt: scene.dt,
            energy,
            opening_only: scene.first,
            records: false,
        }
    }

    /// The number of particles, checked against every vector column (the
    /// kernels index them all by one bound).
    pub(super) fn particles(&self) -> usize {
        let n = self.position.len();
        let columns = [
            self.velocity,
            self.angular_velocity,
            self.velocity_half,
            self.angular_velocity_half,
        ];
        for c in columns {
            assert_eq!(c.len(), n, "particle arrays of unequal length");
        }
        n
    }
}

/// One contact's geometry and kinematics, in the kernel's conventions.
#[derive(Debug, Clone, Copy)]
pub struct ContactInput {
    /// Unit normal from j (or the wall) to i.
    pub n: V3,
    /// Overlap δ > 0 \[m\].
    pub delta: f64,
    /// Effective radius R* \[m\].
    pub r_star: f64,
    /// Effective mass m* \[kg\].
    pub m_star: f64,
    /// Lever arm of i \[m\].
    pub a_i: f64,
    /// Lever arm of j (0 for a wall) \[m\].
    pub a_j: f64,
    /// `v_i − v_j` \[m/s\].
    pub v_rel: V3,
    /// ω_i.
    pub w_i: V3,
    /// ω_j (0 for a wall).
    pub w_j: V3,
    /// Rolling inertia I_r about the contact point (rolling classes only).
    pub i_roll: f64,
    /// Spin inertia of the pair for a torque `+M` on i and `−M` on j,
    /// `(1/I_i + 1/I_j)⁻¹` (wall: `I_i`): `M dt / i_spin` is the change of
    /// `ω_i − ω_j` it makes in one step (rolling classes only).
    pub i_spin: f64,
    /// Half-step `v_i − v_j`, ω_i, ω_j: the spring increments (friction/rolling only).
    pub half: (V3, V3, V3),
    /// `ω_i − ω_j` over which the last step's rolling torque did its work
    /// ([`super::rolling::last_spin`]; rolling classes only).
    pub w_last: V3,
}

/// Force on i, torque on i, torque on j of one touching contact.
///
/// Histories: `hist_t` the tangential spring ξ, `hist_r` the rolling angle
/// θ, `hist_m` the last rolling torque on i — its work over the last step is
/// booked now and it is replaced by this step's (see
/// [`super::rolling`]), `hist_n` the largest overlap δ_max (laws with
/// [`NormalLaw::HISTORY`]). Classes without them leave them untouched.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub fn evaluate<L: NormalLaw, T: TangentialMode, R: RollingMode>(
    p: &PairParams,
    c: &ContactInput,
    hist_t: &mut V3,
    hist_r: &mut V3,
    hist_m: &mut V3,
    hist_n: &mut f64,
    dt: f64,
    s: &mut ContactStats,
) -> (V3, V3, V3) {
    evaluate_with::<L, T, R, true>(p, c, hist_t, hist_r, hist_m, hist_n, dt, s)
}

/// [`evaluate`]; with `ENERGY = false` the normal and tangential elastic
/// energies are not summed into `s.elastic` (forces, histories and
/// dissipation are the same bit for bit).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub fn evaluate_with<L: NormalLaw, T: TangentialMode, R: RollingMode, const ENERGY: bool>(
    p: &PairParams,
    c: &ContactInput,
    hist_t: &mut V3,
    hist_r: &mut V3,
    hist_m: &mut V3,
    hist_n: &mut f64,
    dt: f64,
    s: &mut ContactStats,
) -> (V3, V3, V3) {
    let nt = L::normal(p, c.delta, c.r_star, c.m_star, hist_n);
    let v_n = c.v_rel.dot(&c.n);
    // Tensile force clipped: contacts push, never pull.
    let f_n = (nt.f_elastic - nt.eta_n * v_n).max(0.0);
    if ENERGY {
        s.elastic += nt.energy;
    }
    s.damping += (nt.f_elastic - f_n) * v_n * dt;
    if L::HISTORY {
        // Plastic work: booked with the contact dissipation (see `thornton`).
        s.damping += nt.plastic;
    }
    let mut force = c.n * f_n;
    let mut t_i = V3::zeros();
    let mut t_j = V3::zeros();
    // The springs' stiffness change over the step (δ grew by `−v_n,half dt`).
    let s_change = if T::ACTIVE || R::ACTIVE {
        L::stiffness_change(nt.delta_e, -c.half.0.dot(&c.n) * dt)
    } else {
        0.0
    };
    if L::HISTORY && nt.s_n == 0.0 {
        // Inside a plastic dent: the surfaces have parted, the springs go.
        *hist_t = V3::zeros();
        *hist_r = V3::zeros();
    }
    if T::ACTIVE {
        let tangential = |v: &V3, wi: &V3, wj: &V3| {
            let v_c = v - (wi * c.a_i + wj * c.a_j).cross(&c.n);
            v_c - c.n * v_c.dot(&c.n)
        };
        let v_t = tangential(&c.v_rel, &c.w_i, &c.w_j);
        let v_t_half = tangential(&c.half.0, &c.half.1, &c.half.2);
        let (s_t, eta_t) = L::tangential(p, &nt);
        let f_t = coulomb_force_with::<ENERGY>(
            hist_t,
            &c.n,
            &v_t,
            &v_t_half,
            [s_t, eta_t, p.friction * f_n, s_change, dt],
            s,
        );
        force += f_t;
        let nxf = c.n.cross(&f_t);
        t_i = -nxf * c.a_i;
        t_j = -nxf * c.a_j;
    }
    if R::ACTIVE {
        let w = c.w_i - c.w_j;
        let w_r = w - c.n * w.dot(&c.n);
        let wh = c.half.1 - c.half.2;
        let w_r_half = wh - c.n * wh.dot(&c.n);
        book_last_work(hist_m, &c.w_last, dt, s);
        let m = R::torque(
            hist_r, &c.n, &w_r, &w_r_half, p, c.r_star, f_n, nt.s_n, c.i_roll, c.i_spin, s_change,
            dt, s,
        );
        *hist_m = m;
        t_i += m;
        t_j -= m;
    }
    (force, t_i, t_j)
}

/// A law class's kernel behind one virtual call per step (not per contact).
pub trait ContactClass: Send + Sync {
    /// The class.
    fn class(&self) -> LawClass;
    /// What each slot stores.
    fn layout(&self) -> SlotLayout;
    /// The class's lists.
    fn lists(&self) -> &ContactLists;
    /// Replaces the lists after a rebuild.
    fn set_lists(&mut self, lists: ContactLists);
    /// Adds every block's own-contact sums into `force`/`torque` (to be called
    /// inside the thread pool); block stats are left in the blocks. With
    /// `write_force` (`write_torque`) the sums overwrite the array instead:
    /// the first class of a step needs no zeroing pass (`0 + x = x` bit for
    /// bit, as a sum starting from +0 is never −0).
    fn compute(
        &mut self,
        st: &KernelState,
        force: &mut [V3],
        torque: &mut [V3],
        write_force: bool,
        write_torque: bool,
    );
    /// [`Self::compute`] with the first class's write (`write_force`,
    /// `write_torque` as there), fused with the gather: the blocks are cut
    /// into `chunks` contiguous ranges run in parallel, each in block order,
    /// and a block whose partner shares all come from its own range
    /// ([`ContactLists::gather_from`]) is gathered right after it is
    /// computed, while its records are still in cache; [`Self::gather_block`]
    /// then does the others only. Bit-identical to `compute` + gather (each
    /// particle's sum has the same terms in the same order), whatever
    /// `chunks`. Only for a scene's single class: with several, the gather
    /// of all classes follows all own sums.
    fn compute_fused(
        &mut self,
        st: &KernelState,
        force: &mut [V3],
        torque: &mut [V3],
        write_torque: bool,
        chunks: usize,
    );
    /// [`Self::compute_fused`] with the step's closing kick and the next
    /// step's opening (kick and drift: [`crate::integrate::kick_drift`] with
    /// `close`) fused in, block by block ([`super::sweep`]), for a scene
    /// where nothing but this class makes forces and, with
    /// `open.rotation`, it makes the torques. Not on energy steps (the
    /// books are not summed). Returns the opening's report.
    fn compute_open(
        &mut self,
        p: &mut ParticleStore,
        scene: SceneArgs,
        open: OpenArgs,
        chunks: usize,
    ) -> OpenReport;
    /// Adds the partner shares (`−F`, torque on j) of block `b`'s particles
    /// (`force`/`torque`: that block's slices) in the fixed gather order,
    /// unless [`Self::compute_fused`] already did this step.
    fn gather_block(&self, b: usize, force: &mut [V3], torque: &mut [V3]);
    /// Where this class's fused passes in more than one range spent their
    /// time, summed since assembly.
    fn pass_timing(&self) -> PassTiming;
    /// Raises `f_max[i]` to the largest contact force magnitude of this
    /// step's particle–particle contacts of each particle i (as i or as
    /// partner; after [`Self::compute`] or [`Self::compute_fused`]).
    fn max_contact_force(&self, f_max: &mut [f64]);
    /// The touching particle–particle and particle–wall contacts with a
    /// `marked` particle, at the current positions and radii of `st`: adds
    /// `sign ×` their forces and torques on both particles to `force` and
    /// `torque`, and returns their stored elastic energy as the energy books
    /// count it (normal, tangential and rolling springs) and the dissipation
    /// one step of `st.dt` of them books. Reads the histories, changes
    /// nothing else.
    fn marked_contacts(
        &self,
        st: &KernelState,
        marked: &[bool],
        sign: f64,
        force: &mut [V3],
        torque: &mut [V3],
    ) -> (f64, ContactStats);
}

/// The kernel of law class `<L, T, R>` with its per-pair parameters.
pub struct ClassKernel<L, T, R> {
    class: LawClass,
    /// Parameters of the material pairs in this class.
    params: Vec<PairParams>,
    /// `param_of[a * n + b]`: index into `params` (`u32::MAX`: other class).
    param_of: Vec<u32>,
    lists: ContactLists,
    /// Per block: gathered by the last [`ContactClass::compute_fused`].
    gathered: Vec<bool>,
    /// Where the fused pass cuts the blocks into ranges.
    balance: Balance,
    _law: PhantomData<(L, T, R)>,
}

impl<L: NormalLaw, T: TangentialMode, R: RollingMode> ClassKernel<L, T, R> {
    /// The lists, parameters and gather flags, as the fused pass takes them.
    fn data(&mut self) -> ClassData<'_> {
        ClassData {
            lists: &mut self.lists,
            params: &self.params,
            param_of: &self.param_of,
            gathered: &mut self.gathered,
            balance: &mut self.balance,
        }
    }

    /// A kernel for `params`, looked up through `param_of`.
    pub fn new(class: LawClass, params: Vec<PairParams>, param_of: Vec<u32>) -> Self {
        Self {
            class,
            params,
            param_of,
            lists: ContactLists::default(),
            gathered: Vec::new(),
            balance: Balance::default(),
            _law: PhantomData,
        }
    }

    const LAYOUT: SlotLayout = SlotLayout {
        torque: T::ACTIVE || R::ACTIVE,
        tangential: T::ACTIVE,
        rolling: R::HISTORY,
        rolling_torque: R::ACTIVE,
        normal: L::HISTORY,
    };
}

impl<L: NormalLaw, T: TangentialMode, R: RollingMode> ContactClass for ClassKernel<L, T, R> {
    fn class(&self) -> LawClass {
        self.class
    }
    fn layout(&self) -> SlotLayout {
        Self::LAYOUT
    }
    fn lists(&self) -> &ContactLists {
        &self.lists
    }
    fn set_lists(&mut self, lists: ContactLists) {
        self.lists = lists;
        self.gathered.clear();
    }

    fn compute(
        &mut self,
        st: &KernelState,
        force: &mut [V3],
        torque: &mut [V3],
        write_force: bool,
        write_torque: bool,
    ) {
        self.gathered.clear();
        let params = &self.params;
        let param_of = &self.param_of;
        let ContactLists { blocks, out, .. } = &mut self.lists;
        // Each block's records in `out`, as disjoint mutable slices.
        let mut rest = &mut out[..];
        let mut outs = Vec::with_capacity(blocks.len());
        for blk in blocks.iter() {
            let (mine, tail) = rest.split_at_mut(blk.partner.len() * Self::LAYOUT.stride());
            outs.push(mine);
            rest = tail;
        }
        blocks
            .par_iter_mut()
            .zip(outs)
            .zip(force.par_chunks_mut(BLOCK))
            .zip(torque.par_chunks_mut(BLOCK))
            .for_each(|(((blk, o), f), t)| {
                let store = Store::gathered((write_force, write_torque), blk.first);
                let args = (st, &params[..], &param_of[..], f, t, store);
                if st.energy {
                    compute_block::<L, T, R, true>(blk, o, args);
                } else {
                    compute_block::<L, T, R, false>(blk, o, args);
                }
            });
    }

    fn compute_fused(
        &mut self,
        st: &KernelState,
        force: &mut [V3],
        torque: &mut [V3],
        write_torque: bool,
        chunks: usize,
    ) {
        let c = self.data();
        pass::<L, T, R>(c, st, (force, torque), write_torque, chunks, None);
    }

    fn compute_open(
        &mut self,
        p: &mut ParticleStore,
        scene: SceneArgs,
        open: OpenArgs,
        chunks: usize,
    ) -> OpenReport {
        open_pass::<L, T, R>(self.data(), p, scene, open, chunks)
    }

    fn pass_timing(&self) -> PassTiming {
        self.balance.timing
    }

    fn gather_block(&self, b: usize, force: &mut [V3], torque: &mut [V3]) {
        if self.gathered.get(b).copied().unwrap_or(false) {
            return;
        }
        let l = &self.lists;
        gather_into::<T, R>((&l.rev_offsets, &l.rev), &l.out, 0, b, force, torque);
    }

    fn max_contact_force(&self, f_max: &mut [f64]) {
        let l = &self.lists;
        let stride = Self::LAYOUT.stride();
        f_max.par_chunks_mut(BLOCK).enumerate().for_each(|(b, f)| {
            let own = l.blocks.get(b);
            for (loc, fi) in f.iter_mut().enumerate() {
                let j = b * BLOCK + loc;
                if let Some(blk) = own.filter(|k| loc < k.count) {
                    let (s0, s1) = (blk.offsets[loc] as usize, blk.offsets[loc + 1] as usize);
                    for k in s0..s1 {
                        *fi = fi.max(l.out[(blk.out_start + k) * stride].norm());
                    }
                }
                if j + 1 < l.rev_offsets.len() {
                    let (s, e) = (l.rev_offsets[j] as usize, l.rev_offsets[j + 1] as usize);
                    for &g in &l.rev[s..e] {
                        *fi = fi.max(l.out[g as usize].norm());
                    }
                }
            }
        });
    }

    fn marked_contacts(
        &self,
        st: &KernelState,
        marked: &[bool],
        sign: f64,
        force: &mut [V3],
        torque: &mut [V3],
    ) -> (f64, ContactStats) {
        let (mut sum, mut step) = (0.0, ContactStats::default());
        for blk in &self.lists.blocks {
            let pp = (&self.params[..], &self.param_of[..]);
            let (e, d) = marked_block::<L, T, R>(blk, st, pp, marked, (sign, force, torque));
            sum += e;
            step.merge(&d);
        }
        (sum, step)
    }
}

/// [`ContactClass::marked_contacts`] for one block: each touching contact
/// with a marked particle is evaluated on copies of its histories with
/// `dt = 0`, where `elastic + friction + rolling` of the books is exactly
/// the stored spring energy the next step starts from (uncapped), and again
/// with `st.dt` for the dissipation one step of it books.
fn marked_block<L: NormalLaw, T: TangentialMode, R: RollingMode>(
    blk: &ContactBlock,
    st: &KernelState,
    (params, param_of): (&[PairParams], &[u32]),
    marked: &[bool],
    (sign, force, torque): (f64, &mut [V3], &mut [V3]),
) -> (f64, ContactStats) {
    let nm = st.n_materials;
    let mut s = ContactStats::default();
    let mut step = ContactStats::default();
    let pair = |a: usize, b: usize| -> &PairParams {
        match params {
            [p] => p,
            _ => &params[param_of[a * nm + b] as usize],
        }
    };
    for l in 0..blk.count {
        let i = blk.first + l;
        let ri = st.radius[i];
        for k in blk.offsets[l] as usize..blk.offsets[l + 1] as usize {
            let j = blk.partner[k] as usize;
            if !(marked[i] || marked[j]) {
                continue;
            }
            let d = st.position[i] - st.position[j];
            let (rj, dist) = (st.radius[j], d.norm());
            let delta = ri + rj - dist;
            if delta <= 0.0 {
                continue;
            }
            let own = (st.velocity[i], st.angular_velocity[i], ri, st.mass[i]);
            let c = pair_input::<T, R>(st, (i, j), (d, dist, ri + rj), own, false);
            let p = pair(st.material[i] as usize, st.material[j] as usize);
            let h =
                history_copy::<L, T, R>((&blk.hist_t, &blk.hist_r, &blk.hist_m, &blk.hist_n), k);
            let ((f, t_i, t_j), d) = re_evaluate::<L, T, R>(p, &c, h, st.dt, &mut s);
            step.damping += d;
            force[i] += f * sign;
            force[j] -= f * sign;
            torque[i] += t_i * sign;
            torque[j] += t_j * sign;
        }
        if !marked[i] {
            continue;
        }
        for k in blk.wall_offsets[l] as usize..blk.wall_offsets[l + 1] as usize {
            let face = blk.wall_face[k] as usize;
            let (gap, n) = st.faces[face].gap(&st.position[i]);
            let delta = ri - gap;
            if delta <= 0.0 {
                continue;
            }
            let own = (st.velocity[i], st.angular_velocity[i], ri, st.mass[i]);
            let c = wall_input::<T, R>(st, i, (n, delta), own, false);
            let p = pair(st.material[i] as usize, st.face_material[face] as usize);
            let hist = (
                &blk.wall_hist_t[..],
                &blk.wall_hist_r[..],
                &blk.wall_hist_m[..],
                &blk.wall_hist_n[..],
            );
            let h = history_copy::<L, T, R>(hist, k);
            let ((f, t_i, _), d) = re_evaluate::<L, T, R>(p, &c, h, st.dt, &mut s);
            step.damping += d;
            force[i] += f * sign;
            torque[i] += t_i * sign;
        }
    }
    (s.elastic + s.friction + s.rolling, step)
}

/// The power a contact dissipates \[W\] given the force on i and the
/// torques of its evaluation, at the velocities of `c`: normal damping
/// `(F_e − F_n) v_n`; tangential `η_t |v_t|²` while it sticks, `−F_t·v_t`
/// while it slides; rolling, the spring–dashpot's dashpot `c_r |ω_r|²`
/// below its cap, else (and for the constant torque) `−M·ω_r`. The springs'
/// power is left out: their energy is a state (grain crushing,
/// [`crate::crushing`], half-books this power across a change of radius).
#[inline(always)]
pub fn dissipation_power<L: NormalLaw, T: TangentialMode, R: RollingMode>(
    p: &PairParams,
    c: &ContactInput,
    (f, t_i): (V3, V3),
    hist_n: &mut f64,
) -> f64 {
    let nt = L::normal(p, c.delta, c.r_star, c.m_star, hist_n);
    let v_n = c.v_rel.dot(&c.n);
    let f_n = f.dot(&c.n);
    let mut d = (nt.f_elastic - f_n) * v_n;
    let f_t = f - c.n * f_n;
    if T::ACTIVE {
        let v_c = c.v_rel - (c.w_i * c.a_i + c.w_j * c.a_j).cross(&c.n);
        let v_t = v_c - c.n * v_c.dot(&c.n);
        let cap = p.friction * f_n;
        if f_t.norm() >= cap * (1.0 - 1e-9) {
            d -= f_t.dot(&v_t);
        } else {
            let (_, eta_t) = L::tangential(p, &nt);
            d += eta_t * v_t.norm_squared();
        }
    }
    if R::ACTIVE {
        let m = t_i + c.n.cross(&f_t) * c.a_i;
        let w = c.w_i - c.w_j;
        let w_r = w - c.n * w.dot(&c.n);
        let cap = p.rolling_friction * c.r_star * f_n;
        if R::HISTORY && m.norm() < cap * (1.0 - 1e-9) {
            let k_r = 2.25 * nt.s_n * p.rolling_friction.powi(2) * c.r_star * c.r_star;
            let c_r = 2.0 * super::rolling::ROLLING_DAMPING_RATIO * (c.i_roll * k_r).sqrt();
            d += c_r * w_r.norm_squared();
        } else {
            d -= m.dot(&w_r);
        }
    }
    d
}

/// Slot `k`'s histories `(ξ, θ, last rolling torque, δ_max)` from the
/// class's arrays, zero where the class keeps none.
#[inline(always)]
fn history_copy<L: NormalLaw, T: TangentialMode, R: RollingMode>(
    (t, r, m, n): (&[V3], &[V3], &[V3], &[f64]),
    k: usize,
) -> (V3, V3, V3, f64) {
    let z = V3::zeros();
    (
        if T::ACTIVE { t[k] } else { z },
        if R::HISTORY { r[k] } else { z },
        if R::ACTIVE { m[k] } else { z },
        if L::HISTORY { n[k] } else { 0.0 },
    )
}

/// Contact `c` evaluated on the history copy `h` with `dt = 0` (its stored
/// energy into `s`: `elastic + friction + rolling` is then exactly the spring
/// energy the next step starts from, see [`ContactClass::marked_contacts`]):
/// its forces and torques, and the dissipation it books over `dt`.
#[inline(always)]
pub fn re_evaluate<L: NormalLaw, T: TangentialMode, R: RollingMode>(
    p: &PairParams,
    c: &ContactInput,
    mut h: (V3, V3, V3, f64),
    dt: f64,
    s: &mut ContactStats,
) -> ((V3, V3, V3), f64) {
    let mut hn = h.3;
    let f = evaluate_with::<L, T, R, true>(p, c, &mut h.0, &mut h.1, &mut h.2, &mut h.3, 0.0, s);
    let d = dissipation_power::<L, T, R>(p, c, (f.0, f.1), &mut hn) * dt;
    (f, d)
}

/// Adds the partner shares of block `b`'s particles from `out`, which holds
/// the class's records from index `base` on (all those the block needs).
#[inline(always)]
pub(super) fn gather_into<T: TangentialMode, R: RollingMode>(
    (rev_offsets, rev): (&[u32], &[u32]),
    out: &[V3],
    base: usize,
    b: usize,
    force: &mut [V3],
    torque: &mut [V3],
) {
    let with_torque = makes_torque::<T, R>();
    let stride = if with_torque { 2 } else { 1 };
    for (l, fj) in force.iter_mut().enumerate() {
        let j = b * BLOCK + l;
        let (s, e) = (rev_offsets[j] as usize, rev_offsets[j + 1] as usize);
        // The shares summed from +0 in (block, slot) order, then added to
        // the own sums: `S + O` ([`Store`]).
        let (mut f, mut t) = (V3::zeros(), V3::zeros());
        for &g in &rev[s..e] {
            let g = g as usize - base;
            let rec = &out[g..g + stride];
            f -= rec[0];
            if with_torque {
                t += rec[stride - 1];
            }
        }
        *fj = f + *fj;
        if with_torque {
            torque[l] = t + torque[l];
        }
    }
}

/// Rolling inertia about the contact point: `(Σ 1/(I_k + m_k r_k²))⁻¹`.
#[inline(always)]
fn rolling_inertia(st: &KernelState, i: usize) -> f64 {
    1.0 / st.inv_inertia[i] + st.mass[i] * st.radius[i] * st.radius[i]
}

/// What a block's kernel reads and writes besides its block and records:
/// the state, the parameters, the force and torque sums from the block's
/// first particle on, and how to store into them.
pub(super) type BlockArgs<'a, 'b> = (
    &'a KernelState<'b>,
    &'a [PairParams],
    &'a [u32],
    &'a mut [V3],
    &'a mut [V3],
    Store,
);

/// How a block's kernel stores its sums ([`store_sums`], [`share`]).
///
/// A particle's total is `S + O`: `S` its partner shares (`−F`, and the
/// torque on j) summed from `+0` in (block, slot) order, `O` its own
/// contacts' sum. In the fused pass the particles from `direct` on (up to
/// the end of the sums given) take their shares straight into their sums,
/// which the opening left at zero; the others get `S` from the records, in
/// the gather. Either way the same operations in the same order.
#[derive(Debug, Clone, Copy)]
pub(super) struct Store {
    /// Overwrite the force (torque) with `O` instead of adding it (the
    /// first class of a step; `0 + x = x` bit for bit, as a sum that starts
    /// at `+0` is never `−0`).
    pub write: (bool, bool),
    /// The first particle (internal index) that takes its shares straight
    /// (`usize::MAX`: none).
    pub direct: usize,
    /// The particle of the sums' first entry.
    pub first: usize,
    /// Every record is written ([`KernelState::records`]).
    pub records: bool,
}

impl Store {
    /// Whether partner `j` takes its shares straight into the `len` sums
    /// given (then no one reads the contact's record, which is not written).
    #[inline(always)]
    pub(super) fn straight(&self, j: usize, len: usize) -> bool {
        j >= self.direct && j - self.first < len
    }

    /// Whether the record of a contact with partner `j` is written: where
    /// the partner does not take its share straight into the `len` sums
    /// given, or where every record is read.
    #[inline(always)]
    pub(super) fn writes_record(&self, j: usize, len: usize) -> bool {
        self.records || !self.straight(j, len)
    }

    /// The records and the gather only; overwrite or add per `write`.
    pub(super) fn gathered(write: (bool, bool), first: usize) -> Self {
        Self {
            write,
            direct: usize::MAX,
            first,
            records: true,
        }
    }
}

/// Adds the partner share of a contact (`−f` and the torque `t_j`) straight
/// into partner `j`'s sums, where `store` says `j` takes them so
/// ([`Store::straight`]).
#[inline(always)]
pub(super) fn share<T: TangentialMode, R: RollingMode>(
    (f, t_j): (V3, V3),
    j: usize,
    (force, torque): (&mut [V3], &mut [V3]),
    store: Store,
) {
    if !store.straight(j, force.len()) {
        return;
    }
    let m = j - store.first;
    force[m] -= f;
    if makes_torque::<T, R>() {
        torque[m] += t_j;
    }
}

/// Particle i's velocity, angular velocity (zero where the class makes no
/// torque), radius and mass, read once per particle by the kernel.
pub(super) type Own = (V3, V3, f64, f64);

/// The kernel input of the touching pair `(i, j)` with centre offset
/// `d = x_i − x_j`, its length and `r_i + r_j` (law class `<T, R>`: the
/// spin, rolling and half-step fields only where the class uses them;
/// `first`: the first step after assembly, see [`super::rolling::last_spin`]).
#[inline(always)]
fn pair_input<T: TangentialMode, R: RollingMode>(
    st: &KernelState,
    (i, j): (usize, usize),
    (d, dist, rs): (V3, f64, f64),
    (vi, wi, ri, mi): Own,
    first: bool,
) -> ContactInput {
    let (w, wh) = (st.angular_velocity, st.angular_velocity_half);
    let delta = rs - dist;
    let (rj, mj) = (st.radius[j], st.mass[j]);
    ContactInput {
        n: d / dist,
        delta,
        r_star: ri * rj / rs,
        m_star: mi * mj / (mi + mj),
        a_i: ri - 0.5 * delta,
        a_j: rj - 0.5 * delta,
        v_rel: vi - st.velocity[j],
        w_i: wi,
        w_j: if T::ACTIVE || R::ACTIVE {
            w[j]
        } else {
            V3::zeros()
        },
        i_roll: if R::ACTIVE {
            let (a, b) = (rolling_inertia(st, i), rolling_inertia(st, j));
            a * b / (a + b)
        } else {
            0.0
        },
        i_spin: if R::ACTIVE {
            1.0 / (st.inv_inertia[i] + st.inv_inertia[j])
        } else {
            0.0
        },
        half: if T::ACTIVE || R::ACTIVE {
            (st.velocity_half[i] - st.velocity_half[j], wh[i], wh[j])
        } else {
            (V3::zeros(), V3::zeros(), V3::zeros())
        },
        w_last: if R::ACTIVE {
            last_spin(&(wh[i] - wh[j]), &(wi - w[j]), first)
        } else {
            V3::zeros()
        },
    }
}

/// The kernel input of particle i against a wall face with normal `n` at
/// overlap `delta` (as [`pair_input`]).
#[inline(always)]
fn wall_input<T: TangentialMode, R: RollingMode>(
    st: &KernelState,
    i: usize,
    (n, delta): (V3, f64),
    (vi, wi, ri, mi): Own,
    first: bool,
) -> ContactInput {
    ContactInput {
        n,
        delta,
        r_star: ri,
        m_star: mi,
        a_i: ri - delta,
        a_j: 0.0,
        v_rel: vi,
        w_i: wi,
        w_j: V3::zeros(),
        i_roll: if R::ACTIVE {
            rolling_inertia(st, i)
        } else {
            0.0
        },
        i_spin: if R::ACTIVE {
            1.0 / st.inv_inertia[i]
        } else {
            0.0
        },
        half: if T::ACTIVE || R::ACTIVE {
            (
                st.velocity_half[i],
                st.angular_velocity_half[i],
                V3::zeros(),
            )
        } else {
            (V3::zeros(), V3::zeros(), V3::zeros())
        },
        w_last: if R::ACTIVE {
            last_spin(&st.angular_velocity_half[i], &wi, first)
        } else {
            V3::zeros()
        },
    }
}

/// The forces of block `blk`'s own contacts: sums into `force`/`torque`,
/// partner shares into `out`, histories and stats in the block.
pub(super) fn compute_block<L: NormalLaw, T: TangentialMode, R: RollingMode, const ENERGY: bool>(
    blk: &mut ContactBlock,
    out: &mut [V3],
    (st, params, param_of, force, torque, store): BlockArgs,
) {
    #[cfg(target_arch = "x86_64")]
    if wide_class::<L, T, R>() && super::kernel_avx512::applies(params, st.position.len()) {
        let args = (st, params, param_of, force, torque, store);
        return super::kernel_avx512::compute_block::<ENERGY>(blk, out, args);
    }
    let mut stats = ContactStats::default();
    let nm = st.n_materials;
    let dt = st.dt;
    let first = st.opening_only;
    let mut scratch = V3::zeros();
    // Every particle array cut to one length: one bounds check on a partner
    // index then covers all of them (the compiler merges the others).
    let n = st.particles();
    let (x, v, w) = (st.position, st.velocity, st.angular_velocity);
    let wh = st.angular_velocity_half;
    let (rad, mass, mat) = (&st.radius[..n], &st.mass[..n], &st.material[..n]);
    // The same cut for the input builders.
    let st = &KernelState {
        radius: rad,
        mass,
        inv_inertia: &st.inv_inertia[..n],
        material: mat,
        ..*st
    };
    let single = (params.len() == 1).then(|| &params[0]);
    let stride = if makes_torque::<T, R>() { 2 } else { 1 };
    let mut ahead = Ahead::default();
    for l in 0..blk.count {
        let i = blk.first + l;
        let xi = x[i];
        let vi = v[i];
        let ri = rad[i];
        let mi = mass[i];
        let wi = if T::ACTIVE || R::ACTIVE {
            w[i]
        } else {
            V3::zeros()
        };
        let row = mat[i] as usize * nm;
        let mut fi = V3::zeros();
        let mut ti = V3::zeros();
        let (s0, s1) = (blk.offsets[l] as usize, blk.offsets[l + 1] as usize);
        if s1 > s0 {
            let sums = (&*force, &*torque, store.first);
            ahead.past(blk.partner[s1 - 1] as usize, st, sums);
        }
        for k in s0..s1 {
            let j = blk.partner[k] as usize;
            let d = xi - x[j];
            let dist2 = d.norm_squared();
            let rj = rad[j];
            let rs = ri + rj;
            if dist2 >= rs * rs {
                if store.writes_record(j, force.len()) {
                    out[stride * k] = V3::zeros();
                    if makes_torque::<T, R>() {
                        out[stride * k + 1] = V3::zeros();
                    }
                }
                let h = (
                    &mut blk.hist_t[..],
                    &mut blk.hist_r[..],
                    &mut blk.hist_n[..],
                    &mut blk.hist_m[..],
                );
                let w_last = || last_spin(&(wh[i] - wh[j]), &(w[i] - w[j]), first);
                forget_apart::<L, T, R>(h, k, w_last, dt, &mut stats);
                continue;
            }
            let dist = dist2.sqrt();
            let p = match single {
                Some(p) => p,
                None => &params[param_of[row + mat[j] as usize] as usize],
            };
            let c = pair_input::<T, R>(st, (i, j), (d, dist, rs), (vi, wi, ri, mi), first);
            let delta = c.delta;
            let mut none = (V3::zeros(), V3::zeros());
            let mut no_n = 0.0;
            let ht = slot(T::ACTIVE, &mut blk.hist_t, k, &mut scratch);
            let hr = slot(R::HISTORY, &mut blk.hist_r, k, &mut none.0);
            let hm = slot(R::ACTIVE, &mut blk.hist_m, k, &mut none.1);
            let hn = slot(L::HISTORY, &mut blk.hist_n, k, &mut no_n);
            let (f, t_i, t_j) =
                evaluate_with::<L, T, R, ENERGY>(p, &c, ht, hr, hm, hn, dt, &mut stats);
            stats.contacts += 1;
            note_overlap(&mut stats, delta, ri.min(rj), i);
            fi += f;
            if makes_torque::<T, R>() {
                ti += t_i;
            }
            if store.writes_record(j, force.len()) {
                out[stride * k] = f;
                if makes_torque::<T, R>() {
                    out[stride * k + 1] = t_j;
                }
            }
            share::<T, R>((f, t_j), j, (&mut *force, &mut *torque), store);
        }
        if blk.wall_offsets[l] != blk.wall_offsets[l + 1] {
            let pp = (single, params, param_of);
            let own = (xi, (vi, wi, ri, mi));
            wall_contacts::<L, T, R, ENERGY>(blk, l, st, pp, own, (&mut fi, &mut ti), &mut stats);
        }
        store_sums::<T, R>((fi, ti), (force, torque), l, store);
    }
    blk.stats = stats;
}

/// The parameters of a class: the single pair's, or the table and its index.
pub(super) type ClassParams<'a> = (Option<&'a PairParams>, &'a [PairParams], &'a [u32]);

/// The wall contacts of block particle `l` (its centre, and its velocity,
/// spin, radius and mass `own`), added to its sums `fi`, `ti` after its
/// particle contacts.
#[inline(always)]
pub(super) fn wall_contacts<L: NormalLaw, T: TangentialMode, R: RollingMode, const ENERGY: bool>(
    blk: &mut ContactBlock,
    l: usize,
    st: &KernelState,
    (single, params, param_of): ClassParams,
    (xi, (vi, wi, ri, mi)): (V3, Own),
    (fi, ti): (&mut V3, &mut V3),
    stats: &mut ContactStats,
) {
    let (w0, w1) = (
        blk.wall_offsets[l] as usize,
        blk.wall_offsets[l + 1] as usize,
    );
    let i = blk.first + l;
    let (w, wh) = (st.angular_velocity, st.angular_velocity_half);
    let (dt, first) = (st.dt, st.opening_only);
    // (The particle's material only where several pairs share the class:
    // a single pair's class does not read it, and no other pass of the step
    // touches the array.)
    let row = || st.material[i] as usize * st.n_materials;
    let mut scratch = V3::zeros();
    for k in w0..w1 {
        let face = blk.wall_face[k] as usize;
        let (gap, n) = st.faces[face].gap(&xi);
        let delta = ri - gap;
        if delta <= 0.0 {
            let h = (
                &mut blk.wall_hist_t[..],
                &mut blk.wall_hist_r[..],
                &mut blk.wall_hist_n[..],
                &mut blk.wall_hist_m[..],
            );
            forget_apart::<L, T, R>(h, k, || last_spin(&wh[i], &w[i], first), dt, stats);
            continue;
        }
        let p = match single {
            Some(p) => p,
            None => &params[param_of[row() + st.face_material[face] as usize] as usize],
        };
        let c = wall_input::<T, R>(st, i, (n, delta), (vi, wi, ri, mi), first);
        let mut none = (V3::zeros(), V3::zeros());
        let mut no_n = 0.0;
        let ht = slot(T::ACTIVE, &mut blk.wall_hist_t, k, &mut scratch);
        let hr = slot(R::HISTORY, &mut blk.wall_hist_r, k, &mut none.0);
        let hm = slot(R::ACTIVE, &mut blk.wall_hist_m, k, &mut none.1);
        let hn = slot(L::HISTORY, &mut blk.wall_hist_n, k, &mut no_n);
        let (f, t_i, _) = evaluate_with::<L, T, R, ENERGY>(p, &c, ht, hr, hm, hn, dt, stats);
        stats.contacts += 1;
        note_overlap(stats, delta, ri, i);
        *fi += f;
        if makes_torque::<T, R>() {
            *ti += t_i;
        }
    }
}

/// Forgets the histories that class `<L, T, R>` keeps for apart contact
/// `k` (tangential, rolling and normal springs, as `h` holds them), after
/// booking the last work of its rolling dashpot moment at the relative
/// spin `w_last()`.
#[inline(always)]
fn forget_apart<L: NormalLaw, T: TangentialMode, R: RollingMode>(
    h: (&mut [V3], &mut [V3], &mut [f64], &mut [V3]),
    k: usize,
    w_last: impl FnOnce() -> V3,
    dt: f64,
    stats: &mut ContactStats,
) {
    if T::ACTIVE {
        h.0[k] = V3::zeros();
    }
    if R::HISTORY {
        h.1[k] = V3::zeros();
    }
    if L::HISTORY {
        h.2[k] = 0.0;
    }
    if R::ACTIVE && h.3[k] != V3::zeros() {
        book_last_work(&mut h.3[k], &w_last(), dt, stats);
    }
}

/// Stores block particle `l`'s own sums `fi`, `ti` (`O`) into its force
/// and torque (the torque only where the class makes torque): added to the
/// shares already there where it takes them straight (`S + O`), else
/// written or added per `store.write`.
#[inline(always)]
pub(super) fn store_sums<T: TangentialMode, R: RollingMode>(
    (fi, ti): (V3, V3),
    (force, torque): (&mut [V3], &mut [V3]),
    l: usize,
    store: Store,
) {
    let direct = store.first + l >= store.direct;
    let (write_force, write_torque) = store.write;
    if write_force && !direct {
        force[l] = fi;
    } else {
        force[l] += fi;
    }
    if makes_torque::<T, R>() {
        if write_torque && !direct {
            torque[l] = ti;
        } else {
            torque[l] += ti;
        }
    }
}

/// The history record `k` of a contact when the class keeps that history
/// (`kept`, a constant of the law class), else a throw-away `spare` (the
/// class stores no such array).
#[inline(always)]
fn slot<'a, X>(kept: bool, records: &'a mut [X], k: usize, spare: &'a mut X) -> &'a mut X {
    if kept {
        &mut records[k]
    } else {
        spare
    }
}

/// Keeps the largest `delta / r` of the block and its particle. The division
/// is done only when the ratio can beat the current largest: the product
/// test, relaxed by 4 ulp, never rejects a ratio the division would accept.
#[inline(always)]
pub(super) fn note_overlap(stats: &mut ContactStats, delta: f64, r: f64, i: usize) {
    if delta >= stats.max_overlap * r * (1.0 - 4.0 * f64::EPSILON) {
        let ratio = delta / r;
        if ratio > stats.max_overlap {
            stats.max_overlap = ratio;
            stats.max_overlap_particle = i;
        }
    }
}

/// Whether `<L, T, R>` is Hertz–Mindlin + Coulomb + no rolling, the class
/// with an AVX-512 kernel (folded at compile time).
#[inline(always)]
fn wide_class<L: NormalLaw, T: TangentialMode, R: RollingMode>() -> bool {
    use std::any::TypeId;
    TypeId::of::<L>() == TypeId::of::<super::hertz_mindlin::Hertz>()
        && TypeId::of::<T>() == TypeId::of::<super::friction::Coulomb>()
        && TypeId::of::<R>() == TypeId::of::<super::rolling::NoRolling>()
}

/// Whether class `<T, R>` makes torque (a constant, folded at compile time).
#[inline(always)]
const fn makes_torque<T: TangentialMode, R: RollingMode>() -> bool {
    T::ACTIVE || R::ACTIVE
}

/// The kernel of a law class, monomorphised: the one place options become types.
pub fn make_class(
    class: LawClass,
    params: Vec<PairParams>,
    param_of: Vec<u32>,
) -> Box<dyn ContactClass> {
    macro_rules! k {
        ($l:ty, $t:ty, $r:ty) => {
            Box::new(ClassKernel::<$l, $t, $r>::new(class, params, param_of))
        };
    }
    crate::contact::dispatch_law_class!(class, k)
}
