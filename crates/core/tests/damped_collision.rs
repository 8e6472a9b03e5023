//! A heavily damped head-on collision (restitution 0.1) at `dt = "auto"`:
//! the rebound speed against an independent solution of the same contact
//! law, and the energy books closed.
//!
//! Reference. With the tensile force clipped (the engine's default,
//! REFERENCES.md §3) the Tsuji–Hertz law's restitution out is not the `e`
//! given, but it depends on `e` alone: in `u = δ/δ₀`, `s = t v₀/δ₀` with
//! `δ₀ = (m* v₀² / k)^{2/5}`, `k = (4/3) E* √R*`, the law is
//! `u'' = −max(u^{3/2} + √5 (−β) u^{1/4} u', 0)`, `u(0) = 0`, `u'(0) = 1`,
//! and the restitution out is `−u'` when the contact ends. That ODE is
//! integrated here by classical RK4 at 2·10⁵ steps per unit time (its
//! result moves by < 1e-6 when the step is halved), independently of the
//! engine's velocity Verlet.

mod common;
use common::*;
use soilpen_core::materials::restitution_beta;
use soilpen_core::scene::Scene;
use soilpen_core::Simulation;
use std::path::Path;

/// Restitution out of the clipped Tsuji–Hertz law for `e` in (module doc).
fn clipped_restitution(e: f64) -> f64 {
    let c = 5.0f64.sqrt() * -restitution_beta(e);
    let acc = |u: f64, w: f64| -> f64 {
        if u <= 0.0 {
            return 0.0;
        }
        -(u.powf(1.5) + c * u.powf(0.25) * w).max(0.0)
    };
    let h = 5e-6;
    let (mut u, mut w) = (0.0f64, 1.0f64);
    loop {
        let (k1u, k1w) = (w, acc(u, w));
        let (k2u, k2w) = (w + 0.5 * h * k1w, acc(u + 0.5 * h * k1u, w + 0.5 * h * k1w));
        let (k3u, k3w) = (w + 0.5 * h * k2w, acc(u + 0.5 * h * k2u, w + 0.5 * h * k2w));
        let (k4u, k4w) = (w + h * k3w, acc(u + h * k3u, w + h * k3w));
        u += h / 6.0 * (k1u + 2.0 * k2u + 2.0 * k3u + k4u);
        w += h / 6.0 * (k1w + 2.0 * k2w + 2.0 * k3w + k4w);
        if u <= 0.0 && w < 0.0 {
            return -w;
        }
    }
}

/// Two quartz grains (r = 2 mm) meeting head on at 5 m/s each, without
/// gravity, restitution 0.1 and friction 0.3, at `dt = "auto"`.
fn scene_text() -> String {
    r#"[simulation]
duration = 1.0e-4
dt = "auto"
gravity = [0.0, 0.0, 0.0]
threads = 1

"#
    .to_string()
        + &material("quartz", 7.0e10, 0.25, 2650.0)
        + &hertz_mindlin("quartz", "quartz", 0.1, 0.3)
        + &particle([-0.0020001, 0.0, 0.0], [5.0, 0.0, 0.0], 0.002, "quartz")
        + &particle([0.0020001, 0.0, 0.0], [-5.0, 0.0, 0.0], 0.002, "quartz")
}

#[test]
fn reference_restitution_is_resolved() {
    // The clipped law's known shape (chung_ooi.rs pins 0.3249 at e = 0.2):
    // clipping raises the restitution, more so the lower e.
    let e01 = clipped_restitution(0.1);
    let e02 = clipped_restitution(0.2);
    println!("clipped restitution out: e=0.1 → {e01:.6}, e=0.2 → {e02:.6}");
    assert!((e02 - 0.3249).abs() < 1e-3, "{e02}");
    assert!(e01 > 0.1 && e01 < e02, "{e01}");
    assert!((clipped_restitution(1.0) - 1.0).abs() < 1e-6);
}

/// Restitution out, |energy balance| / input and the dt reason of the
/// collision at `dt_safety` (`None`: the default).
fn collide(dt_safety: Option<f64>) -> (f64, f64, String) {
    let text = match dt_safety {
        Some(s) => {
            scene_text().replace("dt = \"auto\"", &format!("dt = \"auto\"\ndt_safety = {s}"))
        }
        None => scene_text(),
    };
    let scene = Scene::from_toml_str(&text, None).unwrap();
    let mut sim = Simulation::new(&scene, Path::new(".")).unwrap();
    let e0 = sim.energy().stored();
    // The contact lasts < 1e-5 s; 2e-5 s sees it end.
    sim.step((2e-5 / sim.dt()).ceil() as u64).unwrap();
    let v = sim.velocities();
    let e_out = (v[1][0] - v[0][0]) / 10.0;
    let balance = sim.energy().balance.abs() / e0;
    println!(
        "dt {:.4e} s ({}); e_out {e_out:.5}; balance {balance:.3e}",
        sim.dt(),
        sim.dt_reason()
    );
    (e_out, balance, sim.dt_reason())
}

#[test]
fn restitution_0_1_collision_at_auto_dt_rebounds_at_the_law_s_speed() {
    let want = clipped_restitution(0.1);
    let (e_out, balance, reason) = collide(None);
    // The auto step carries the damped-stability factor of restitution 0.1.
    assert!(reason.contains("× 0.576"), "{reason}");
    let err = (e_out - want) / want;
    // Halving the step shrinks the error at least 1.5× (measured 2.8×:
    // between first and second order, as the contact opens and, clipped,
    // closes between steps): the rebound converges to the reference.
    let (e_half, _, _) = collide(Some(0.1));
    let err_half = (e_half - want) / want;
    println!("e_out {e_out:.5} / {e_half:.5} vs {want:.5}: errors {err:+.3e} / {err_half:+.3e}");
    assert!(
        err_half.abs() * 1.5 < err.abs(),
        "convergence: {err} / {err_half}"
    );
    // At the auto step (~30 steps per contact) it measured +1.2 %: 2 %
    // bounds it, with the convergence just checked.
    assert!(err.abs() < 0.02, "e_out {e_out} vs {want}");
    // The books close to the issue's 1 % of the input energy.
    assert!(balance < 0.01, "balance {balance}");
}
