//! How a strong dashpot shrinks the auto step.
//!
//! The contact laws see the *predicted* full-step velocity
//! `v_pred = v_{n+1/2} + a_n dt/2` (see [`crate::integrate`]), so the
//! dashpot force of step `n+1` leans on the acceleration of step `n`. For
//! the damped oscillator `ẍ = −ω² x − 2ζω ẋ` one step of this scheme has the
//! characteristic polynomial `λ(λ−1)² + h²λ² + hζ(3λ−1)(λ−1) = 0`
//! (`h = ω dt`); its root leaves the unit circle through `λ = −1` at
//!
//! `h_crit(ζ) = 2 (√(1 + 4ζ²) − 2ζ)`,
//!
//! the central-difference limit `2(√(1+ζ²) − ζ)` with ζ doubled (the
//! half-step velocity of LAMMPS has the latter). Near `h_crit` the dashpot
//! force alternates from step to step: the motion barely changes (the
//! alternation averages out), but the damping work booked with `v_pred`
//! grows — the stability suite's restitution-0.1 member booked 11 % too
//! much damping at `dt_safety` 0.2, 5.2 % of the input energy, while its
//! final kinetic energy moved by 0.2 %.
//!
//! The stable fractions of [`super::RAYLEIGH_STABLE_FRACTION`] and
//! [`super::CONTACT_STABLE_FRACTION`], and the default `dt_safety`, were
//! measured on members with restitution [`REFERENCE_RESTITUTION`] (the
//! suite's base, the sand of the bundled cases). A law that damps more
//! scales the auto step by `h_crit(ζ) / h_crit(ζ_ref)`; one that damps less
//! keeps the step (the factor is capped at 1). The damping ratio against
//! the tangent stiffness is `ζ = −√(5/6) β` for Hertz and `−β` for the
//! linear spring, `β = ln e / √(ln²e + π²)`: half the law's `damping`
//! coefficient in both cases.

use crate::materials::{restitution_beta, MaterialTable};
use crate::scene::ContactModelKind;

/// Restitution of the members on which the stable fractions were measured.
pub const REFERENCE_RESTITUTION: f64 = 0.5;

/// `h_crit(ζ) = ω dt` at the stability limit of the predicted-velocity
/// dashpot (see the module doc); `2` without damping.
pub fn critical_omega_dt(zeta: f64) -> f64 {
    2.0 * ((1.0 + 4.0 * zeta * zeta).sqrt() - 2.0 * zeta)
}

/// Damping ratio `ζ` of a law of `model` with restitution `e` (module doc).
pub fn damping_ratio(model: ContactModelKind, e: f64) -> f64 {
    let zeta = -restitution_beta(e);
    match model {
        ContactModelKind::HertzMindlin => (5.0f64 / 6.0).sqrt() * zeta,
        ContactModelKind::Linear => zeta,
    }
}

/// The factor on the auto step for one law: `h_crit(ζ) / h_crit(ζ_ref)`,
/// capped at 1.
pub fn step_factor(model: ContactModelKind, e: f64) -> f64 {
    let zeta = damping_ratio(model, e);
    let zeta_ref = damping_ratio(model, REFERENCE_RESTITUTION);
    (critical_omega_dt(zeta) / critical_omega_dt(zeta_ref)).min(1.0)
}

/// The smallest [`step_factor`] over the laws that particles of the
/// `present` materials use (against particles, walls or a projectile), with
/// the law that sets it; `None` when no law damps more than the reference.
pub fn auto_step_factor(table: &MaterialTable, present: &[bool]) -> Option<(f64, String)> {
    let nm = table.materials.len();
    let mut worst: Option<(f64, String)> = None;
    for a in (0..nm).filter(|&a| present.get(a).copied().unwrap_or(false)) {
        for b in 0..nm {
            let Some(k) = table.law_of(a, b) else {
                continue;
            };
            let law = &table.laws[k];
            let e = law.params.restitution;
            let f = step_factor(law.class.model, e);
            if f < 1.0 && worst.as_ref().is_none_or(|w| f < w.0) {
                worst = Some((f, format!("restitution {e} of {}", law.label)));
            }
        }
    }
    worst
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Mean growth per step of the scheme on the damped oscillator over
    /// 4000 steps (→ its spectral radius), from the update rule itself
    /// (state `x`, `v dt`, `a dt²`).
    fn growth(h: f64, zeta: f64) -> f64 {
        let step = |(x, v, b): (f64, f64, f64)| {
            let vh = v + 0.5 * b;
            let x2 = x + vh;
            let vp = vh + 0.5 * b;
            let b2 = -h * h * x2 - 2.0 * zeta * h * vp;
            (x2, vh + 0.5 * b2, b2)
        };
        let norm = |s: (f64, f64, f64)| (s.0 * s.0 + s.1 * s.1 + s.2 * s.2).sqrt();
        let (mut s, mut log_sum, n) = ((1.0, 0.3, -0.2), 0.0, 4000);
        for _ in 0..n {
            let next = step(s);
            let g = norm(next) / norm(s);
            log_sum += g.ln();
            s = (next.0 / g, next.1 / g, next.2 / g);
        }
        (log_sum / n as f64).exp()
    }

    #[test]
    fn the_closed_form_limit_is_where_the_scheme_turns_unstable() {
        for zeta in [0.0, 0.2, 0.54, 0.9] {
            let h = critical_omega_dt(zeta);
            // 2 % either side of the limit: decaying inside (neutral without
            // damping: 1 to the 1e-3 a bounded oscillation leaves in a mean
            // over 4000 steps), growing by > 3 % a step outside.
            assert!(growth(0.98 * h, zeta) < 1.001, "{zeta}");
            assert!(growth(1.02 * h, zeta) > 1.03, "{zeta}");
        }
        assert_eq!(critical_omega_dt(0.0), 2.0);
    }

    #[test]
    fn factor_is_one_at_and_above_the_reference_restitution() {
        let hertz = ContactModelKind::HertzMindlin;
        assert_eq!(step_factor(hertz, 0.5), 1.0);
        assert_eq!(step_factor(hertz, 0.9), 1.0);
        // e = 0.1: ζ = √(5/6)·0.5911 = 0.5396, ζ_ref = √(5/6)·0.2155 = 0.1967;
        // h_crit 0.7841 / 1.3624 = 0.5755.
        let f = step_factor(hertz, 0.1);
        assert!((f - 0.5755).abs() < 5e-4, "{f}");
    }
}
