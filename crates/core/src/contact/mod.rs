//! Contact mechanics: the laws, their history, and the parallel force kernel.
//!
//! A contact law is three independent choices fixed at assembly and
//! monomorphised into the kernel ([`kernel::evaluate`]):
//! a [`NormalLaw`] ([`hertz_mindlin::Hertz`], its elastic–plastic variant
//! [`thornton::ThorntonPlastic`] or [`linear::LinearSpring`]),
//! a [`TangentialMode`] ([`friction::Frictionless`] or [`friction::Coulomb`])
//! and a [`RollingMode`] ([`rolling::NoRolling`], [`rolling::ConstantTorque`],
//! [`rolling::SpringDashpot`]). Options are associated constants, so a
//! frictionless kernel contains no tangential code and stores no history.
//!
//! Conventions (all kernels):
//! - `n` is the unit normal from particle j (or the wall) to particle i;
//!   overlap `δ = r_i + r_j − |x_i − x_j|` (wall: `r_i − gap`).
//! - **Tensile normal force is clipped**: `F_n = max(0, F_elastic + F_damping)`.
//!   Clipping drops the attractive damping force near separation, so the
//!   achieved restitution is slightly above the unclipped one; with the Tsuji
//!   damping of §3 the measured relation is tabulated in
//!   [`hertz_mindlin`] (and pinned by `tests/chung_ooi.rs`).
//! - **Torque lever arm**: from the centre to the contact point,
//!   `a_i = r_i − δ/2` for particle–particle and `a_i = r_i − δ` for a wall
//!   (the contact point lies on the wall surface).

/// Expands `$make!(NormalLaw, TangentialMode, RollingMode)` for the law
/// combination of a [`kernel::LawClass`]: the one place where scene options
/// become types, shared by the particle kernels and the projectile kernels.
macro_rules! dispatch_law_class {
    ($class:expr, $make:ident) => {{
        use $crate::contact::friction::{Coulomb, Frictionless};
        use $crate::contact::hertz_mindlin::Hertz;
        use $crate::contact::linear::LinearSpring;
        use $crate::contact::rolling::{ConstantTorque, NoRolling, SpringDashpot};
        use $crate::contact::thornton::ThorntonPlastic as Tp;
        use $crate::scene::{ContactModelKind as M, RollingModelKind as Rk};
        match ($class.model, $class.friction, $class.rolling) {
            (M::HertzMindlin, false, None) if $class.plastic => $make!(Tp, Frictionless, NoRolling),
            (M::HertzMindlin, true, None) if $class.plastic => $make!(Tp, Coulomb, NoRolling),
            (M::HertzMindlin, false, Some(Rk::Constant)) if $class.plastic => {
                $make!(Tp, Frictionless, ConstantTorque)
            }
            (M::HertzMindlin, true, Some(Rk::Constant)) if $class.plastic => {
                $make!(Tp, Coulomb, ConstantTorque)
            }
            (M::HertzMindlin, false, Some(Rk::SpringDashpot)) if $class.plastic => {
                $make!(Tp, Frictionless, SpringDashpot)
            }
            (M::HertzMindlin, true, Some(Rk::SpringDashpot)) if $class.plastic => {
                $make!(Tp, Coulomb, SpringDashpot)
            }
            (M::HertzMindlin, false, None) => $make!(Hertz, Frictionless, NoRolling),
            (M::HertzMindlin, true, None) => $make!(Hertz, Coulomb, NoRolling),
            (M::HertzMindlin, false, Some(Rk::Constant)) => {
                $make!(Hertz, Frictionless, ConstantTorque)
            }
            (M::HertzMindlin, true, Some(Rk::Constant)) => $make!(Hertz, Coulomb, ConstantTorque),
            (M::HertzMindlin, false, Some(Rk::SpringDashpot)) => {
                $make!(Hertz, Frictionless, SpringDashpot)
            }
            (M::HertzMindlin, true, Some(Rk::SpringDashpot)) => {
                $make!(Hertz, Coulomb, SpringDashpot)
            }
            (M::Linear, false, None) => $make!(LinearSpring, Frictionless, NoRolling),
            (M::Linear, true, None) => $make!(LinearSpring, Coulomb, NoRolling),
            (M::Linear, false, Some(Rk::Constant)) => {
                $make!(LinearSpring, Frictionless, ConstantTorque)
            }
            (M::Linear, true, Some(Rk::Constant)) => $make!(LinearSpring, Coulomb, ConstantTorque),
            (M::Linear, false, Some(Rk::SpringDashpot)) => {
                $make!(LinearSpring, Frictionless, SpringDashpot)
            }
            (M::Linear, true, Some(Rk::SpringDashpot)) => {
                $make!(LinearSpring, Coulomb, SpringDashpot)
            }
        }
    }};
}
pub(crate) use dispatch_law_class;

mod balance;
pub use balance::PassTiming;
#[allow(unsafe_code)]
pub mod column;
pub mod friction;
pub mod hertz_mindlin;
pub mod history;
pub mod kernel;
#[cfg(target_arch = "x86_64")]
#[allow(unsafe_code)]
mod kernel_avx512;
#[allow(unsafe_code)]
mod prefetch;
#[cfg(target_arch = "x86_64")]
pub use kernel_avx512::{set_wide_kernel, wide_kernel_active};
#[allow(unsafe_code)]
pub mod sweep;

/// Whether the AVX-512 contact kernel runs (never on this architecture).
#[cfg(not(target_arch = "x86_64"))]
pub fn wide_kernel_active() -> bool {
    false
}

/// Switches the AVX-512 contact kernel (none on this architecture: no effect).
#[cfg(not(target_arch = "x86_64"))]
pub fn set_wide_kernel(_enabled: bool) {}
pub mod linear;
pub mod rolling;
pub mod thornton;

use crate::materials::PairParams;
use nalgebra::Vector3;

/// 3-vector of f64.
pub type V3 = Vector3<f64>;

/// What a normal law gives for one contact.
#[derive(Debug, Clone, Copy)]
pub struct NormalTerms {
    /// Elastic normal force (≥ 0) \[N\].
    pub f_elastic: f64,
    /// Normal damping coefficient η_n (`F_d = −η_n v_n`) \[N·s/m\].
    pub eta_n: f64,
    /// Normal contact stiffness `S_n = dF/dδ` \[N/m\].
    pub s_n: f64,
    /// Stored normal elastic energy \[J\].
    pub energy: f64,
    /// Law-specific auxiliary (Hertz: `√(R* δ)`, the contact radius),
    /// reused by the tangential stiffness.
    pub aux: f64,
    /// Overlap of the elastic curve the contact is on (Hertz, linear: δ;
    /// [`thornton`]: δ − δ_p on unloading), for [`NormalLaw::stiffness_change`].
    pub delta_e: f64,
    /// Plastic work done this step \[J\] (0 for elastic laws).
    pub plastic: f64,
}

/// Normal force law and its tangential stiffness (Mindlin or linear).
pub trait NormalLaw: Send + Sync + 'static {
    /// Name for messages.
    const NAME: &'static str;
    /// True: the law keeps the largest overlap δ_max of each contact (a
    /// per-slot history); false: `normal` never touches `delta_max`.
    const HISTORY: bool = false;
    /// Normal terms at overlap `delta`, effective radius `r_star`, mass
    /// `m_star`; `delta_max` is the contact's history (laws with `HISTORY`).
    fn normal(
        p: &PairParams,
        delta: f64,
        r_star: f64,
        m_star: f64,
        delta_max: &mut f64,
    ) -> NormalTerms;
    /// Tangential stiffness `S_t` and damping `η_t` given the normal terms.
    fn tangential(p: &PairParams, n: &NormalTerms) -> (f64, f64);
    /// Relative change of the tangential (and rolling) stiffness over one
    /// step, `(S − S_prev)/S`, at elastic overlap `delta` now
    /// ([`NormalTerms::delta_e`]) after it grew by `growth` over the step
    /// (`S_prev` at `delta − growth`; 0 if that is not positive). Exact over
    /// the step, not the rate `Ṡ/S dt`, see [`friction`].
    fn stiffness_change(delta: f64, growth: f64) -> f64;
}

/// Whether a pair class carries Coulomb friction (and thus tangential history).
pub trait TangentialMode: Send + Sync + 'static {
    /// True: tangential spring, history and torque are compiled in.
    const ACTIVE: bool;
}

/// Rolling resistance of a pair class.
pub trait RollingMode: Send + Sync + 'static {
    /// True: rolling torque is compiled in.
    const ACTIVE: bool;
    /// True: a rolling-angle history is stored per contact.
    const HISTORY: bool;
    /// Rolling torque on particle i (−that on j) for relative rolling velocity
    /// `omega_r` (tangential part of `ω_i − ω_j`, full step; `omega_r_half`
    /// at the half step increments the spring). `i_roll` is the rolling
    /// inertia about the contact point (the dashpot), `i_spin` the pair's spin
    /// inertia for this torque, `(1/I_i + 1/I_j)⁻¹` (wall: `I_i`): a torque `M`
    /// changes `ω_i − ω_j` by `M dt / i_spin` in one step; `s_change` is the
    /// relative change of `S_n` over the step ([`NormalLaw::stiffness_change`]).
    /// The torque's work
    /// is booked by the kernel one step late ([`rolling::book_last_work`]);
    /// a law books here only what it stores (elastic energy).
    #[allow(clippy::too_many_arguments)]
    fn torque(
        hist: &mut V3,
        n: &V3,
        omega_r: &V3,
        omega_r_half: &V3,
        p: &PairParams,
        r_star: f64,
        f_n: f64,
        s_n: f64,
        i_roll: f64,
        i_spin: f64,
        s_change: f64,
        dt: f64,
        stats: &mut ContactStats,
    ) -> V3;
}

/// Sums over contacts of one step (summed block by block in a fixed order).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ContactStats {
    /// Stored elastic energy (normal, tangential and rolling springs) \[J\].
    pub elastic: f64,
    /// Energy dissipated by viscous damping this step \[J\].
    pub damping: f64,
    /// Energy dissipated by Coulomb sliding this step \[J\].
    pub friction: f64,
    /// Energy dissipated by rolling resistance this step \[J\].
    pub rolling: f64,
    /// Number of touching contacts.
    pub contacts: usize,
    /// Largest overlap / smaller radius.
    pub max_overlap: f64,
    /// Internal index of the particle with the largest overlap ratio.
    pub max_overlap_particle: usize,
}

impl ContactStats {
    /// Adds `o` after `self` (order matters only for the floating sums, and
    /// callers always merge in block order).
    pub fn merge(&mut self, o: &ContactStats) {
        self.elastic += o.elastic;
        self.damping += o.damping;
        self.friction += o.friction;
        self.rolling += o.rolling;
        self.contacts += o.contacts;
        if o.max_overlap > self.max_overlap {
            self.max_overlap = o.max_overlap;
            self.max_overlap_particle = o.max_overlap_particle;
        }
    }
}
