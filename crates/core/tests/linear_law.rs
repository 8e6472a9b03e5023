//! The linear spring–dashpot law against its closed-form solution: a
//! head-on collision of two equal grains, at restitution 1, 0.5 and 0.2.
//!
//! Reference. In the overlap `x` the law is the damped oscillator
//! `x'' + 2ζω x' + ω² x = 0` while the force `k x + γ x'` is compressive,
//! with `ω = √(k/m*)`, `γ = 2ζ√(k m*)` and `ζ = −ln e / √(ln²e + π²)`
//! (REFERENCES.md §3). From `x(0) = 0`, `x'(0) = v`:
//! `x = v/ω_d e^{−ζωt} sin ω_d t`, `ω_d = ω√(1−ζ²)`. The force (tension
//! clipped, the engine's rule) falls to zero at `ω_d t = θ` with
//! `tan θ = −2ζ√(1−ζ²)/(1−2ζ²)`, θ in (π/2, π]; from then the grains move
//! apart at the constant speed `−x'(θ)`, which is the restitution out
//! (above `e`: the unclipped law would end at θ = π with exactly `e`),
//! and the overlap closes `x(θ)/(−x'(θ))` later. The largest overlap is
//! at `tan ω_d t = √(1−ζ²)/ζ`.

mod common;
use common::*;
use soilpen_core::materials::restitution_beta;
use std::f64::consts::PI;

const R: f64 = 0.002;
const K: f64 = 1.0e5;
const V: f64 = 1.0;

/// `(largest overlap, geometric contact time, restitution out)` in closed form.
fn closed_form(e: f64, m_star: f64) -> (f64, f64, f64) {
    let zeta = -restitution_beta(e);
    let omega = (K / m_star).sqrt();
    let s = (1.0 - zeta * zeta).sqrt();
    let wd = omega * s;
    let x = |t: f64| 2.0 * V / wd * (-zeta * omega * t).exp() * (wd * t).sin();
    let xdot =
        |t: f64| 2.0 * V * (-zeta * omega * t).exp() * ((wd * t).cos() - zeta / s * (wd * t).sin());
    let theta = PI - (2.0 * zeta * s).atan2(1.0 - 2.0 * zeta * zeta);
    let t_end = theta / wd;
    let t_peak = s.atan2(zeta) / wd;
    let out = -xdot(t_end);
    (x(t_peak), t_end + x(t_end) / out, out / (2.0 * V))
}

#[test]
fn head_on_collision_follows_the_clipped_damped_oscillator() {
    let m = 2650.0 * 4.0 / 3.0 * PI * R.powi(3);
    let m_star = m / 2.0;
    let t_c = PI / (K / m_star).sqrt();
    for e in [1.0, 0.5, 0.2] {
        let text = simulation(1.0, Some(t_c / 2000.0), Some([0.0; 3]), 1)
            + &material("quartz", 7.0e10, 0.25, 2650.0)
            + &linear("quartz", "quartz", e, K, 0.0)
            + &particle([-R - 1e-6, 0.0, 0.0], [V, 0.0, 0.0], R, "quartz")
            + &particle([R + 1e-6, 0.0, 0.0], [-V, 0.0, 0.0], R, "quartz");
        let mut sim = sim(&scene_from(&text));
        let hit = impact(&mut sim, |x| 2.0 * R - (x[1][0] - x[0][0]), 0);
        let (d_max, t_geo, e_out) = closed_form(e, m_star);
        let e_sim = hit.speed_out / hit.speed_in;
        println!(
            "e = {e}: overlap {:.6e} / {d_max:.6e}, contact {:.6e} / {t_geo:.6e} s, e_out {e_sim:.6} / {e_out:.6}",
            hit.max_overlap, hit.duration
        );
        // 2000 steps per contact: the sampled peak and the interpolated
        // ends are good to ~1e-5, the dashpot's velocity to ~ζωdt ≈ 1e-3.
        assert!(rel(hit.max_overlap, d_max) < 2e-3, "overlap at e = {e}");
        assert!(rel(hit.duration, t_geo) < 2e-3, "contact time at e = {e}");
        assert!(rel(e_sim, e_out) < 2e-3, "restitution out at e = {e}");
    }
    // The clipped relation, not the unclipped one: at e = 0.2 it is 0.3245.
    let (_, _, e_out) = closed_form(0.2, m_star);
    assert!((e_out - 0.3245).abs() < 5e-4, "{e_out}");
}
