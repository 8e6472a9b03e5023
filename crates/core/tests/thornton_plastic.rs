//! The elastic–perfectly-plastic normal law (Thornton 1997,
//! `yield_pressure`): restitution against Thornton's closed form on a rigid
//! wall and between two spheres (`e = 1` below the yield speed), the peak
//! force against the analytic loading curve, the energy books with grains
//! crushing at a projectile face, and the refusal of bad input.

mod common;
use common::*;
use soilpen_core::contact::thornton::{thornton_impact, thornton_restitution, yield_speed};
use soilpen_core::scene::{Scene, SceneError};
use soilpen_core::Simulation;
use std::path::Path;

const P_Y: f64 = 3.0e8;
const R: f64 = 0.01;
const E: f64 = 7.0e10;
const NU: f64 = 0.3;
const RHO: f64 = 2700.0;

/// An aluminium sphere (or two) with the Thornton law on every pair; the
/// wall is rigid (E = 1e20 Pa: E* of the sphere alone).
fn impact_scene(particles: &str, dt: f64) -> Scene {
    scene_from(&format!(
        r#"
[simulation]
duration = 1.0
dt = {dt:e}
gravity = [0.0, 0.0, 0.0]
threads = 1

[[materials]]
name = "al"
youngs_modulus = {E:e}
poisson_ratio = {NU}
density = {RHO}

[[materials]]
name = "rigid"
youngs_modulus = 1.0e20
poisson_ratio = 0.3
density = 7800.0

[[interactions]]
materials = ["al", "rigid"]
model = "hertz-mindlin"
restitution = 1.0
yield_pressure = {P_Y:e}

[[interactions]]
materials = ["al", "al"]
model = "hertz-mindlin"
restitution = 1.0
yield_pressure = {P_Y:e}

[[walls]]
type = "plane"
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]
material = "rigid"
{particles}
"#
    ))
}

fn mass() -> f64 {
    RHO * 4.0 / 3.0 * std::f64::consts::PI * R.powi(3)
}

fn sim_of(s: &Scene) -> Simulation {
    Simulation::new(s, Path::new(".")).expect("assembles")
}

#[test]
fn restitution_and_peak_force_on_a_rigid_wall_follow_thornton() {
    let e_star = E / (1.0 - NU * NU);
    let m = mass();
    let v_y = yield_speed(P_Y, e_star, R, m);
    let mut rows = Vec::new();
    for ratio in [0.5, 2.0, 10.0, 50.0] {
        let v = ratio * v_y;
        let (_, f_max, _) = thornton_impact(P_Y, e_star, R, m, v);
        let (_, _, t_hertz) = hertz_exact(e_star, R, m, v);
        // ≥ 2000 steps over the Hertz contact time (the plastic one is longer).
        let dt = t_hertz / 2000.0;
        let mut sim = sim_of(&impact_scene(
            &format!(
                "[[particles]]\nposition = [0.0, 0.0, {:e}]\nvelocity = [0.0, 0.0, {:e}]\nradius = {R}\nmaterial = \"al\"",
                R * (1.0 + 1e-9),
                -v
            ),
            dt,
        ));
        let got = impact(&mut sim, |x| R - x[0][2], 2);
        let e = got.speed_out / got.speed_in;
        let e_th = thornton_restitution(v, v_y);
        let ef = rel(got.max_force, f_max);
        rows.push((ratio, e, e_th, got.max_force, f_max));
        // Velocity Verlet at ≥ 2000 steps per contact: the restitution to
        // O(1e-4) (1 % allowed), the peak force — read from m Δv/dt, the
        // mean of the two ends of a step — to O(dt/t_c) (1 % allowed).
        if ratio < 1.0 {
            assert!((e - 1.0).abs() < 1e-6, "below v_y: e = {e}");
        } else {
            assert!(rel(e, e_th) < 0.01, "v/v_y = {ratio}: e {e} vs {e_th}");
        }
        assert!(
            ef < 0.01,
            "v/v_y = {ratio}: F_max {} vs {f_max}",
            got.max_force
        );
        // The plastic work is the only dissipation (restitution = 1: no dashpot).
        let en = sim.energy();
        let k0 = 0.5 * m * v * v;
        assert!(
            rel(en.damping, k0 * (1.0 - e_th * e_th)) < 0.01 || ratio < 1.0,
            "{ratio}: plastic work {} vs {}",
            en.damping,
            k0 * (1.0 - e_th * e_th)
        );
    }
    println!("v/v_y (v_y = {v_y:.4e} m/s), e, e Thornton, F_max, F_max analytic: {rows:.5?}");
}

#[test]
fn two_spheres_rebound_with_thornton_restitution() {
    // Equal spheres at ±v: E* = E/(2(1−ν²)), R* = R/2, m* = m/2, closing speed 2v.
    let e_star = E / (2.0 * (1.0 - NU * NU));
    let (r_star, m_star) = (R / 2.0, mass() / 2.0);
    let v_y = yield_speed(P_Y, e_star, r_star, m_star);
    let v_rel = 20.0 * v_y;
    let (_, _, t_hertz) = hertz_exact(e_star, r_star, m_star, v_rel);
    let p = |x: f64, v: f64| {
        format!("[[particles]]\nposition = [{x:e}, 0.0, 0.5]\nvelocity = [{v:e}, 0.0, 0.0]\nradius = {R}\nmaterial = \"al\"\n")
    };
    let gap = R * (1.0 + 1e-9);
    let text = p(-gap, 0.5 * v_rel) + &p(gap, -0.5 * v_rel);
    let mut sim = sim_of(&impact_scene(&text, t_hertz / 2000.0));
    let got = impact(&mut sim, |x| 2.0 * R - (x[1][0] - x[0][0]).abs(), 0);
    let e = got.speed_out / got.speed_in;
    let e_th = thornton_restitution(v_rel, v_y);
    println!("two spheres at v/v_y = 20: e {e:.5} (Thornton {e_th:.5})");
    assert!(rel(e, e_th) < 0.01, "{e} vs {e_th}");
}

/// A 10 mm steel sphere at 3 m/s into 216 free sand grains, every pair
/// with `p_y` = 2 MPa (yield overlap ≈ 1.6e-6 m, far below the impact's).
fn run_books(restitution: f64, friction: f64, gravity: f64, dt_safety: f64) -> (Simulation, f64) {
    let law = |pair: &str| {
        format!(
            "[[interactions]]\nmaterials = {pair}\nmodel = \"hertz-mindlin\"\nrestitution = {restitution}\nfriction = {friction}\nyield_pressure = 2.0e6\n"
        )
    };
    let mut s = scene_from(&format!(
        r#"
[simulation]
duration = 1.0
gravity = [0.0, 0.0, {gravity}]
threads = 2

[[materials]]
name = "sand"
youngs_modulus = 1.0e8
poisson_ratio = 0.3
density = 2650.0

[[materials]]
name = "steel"
youngs_modulus = 2.0e11
poisson_ratio = 0.3
density = 7850.0

{}
{}
[projectile]
material = "steel"
shape = "sphere"
diameter = 0.01
position = [0.0061, 0.0059, 0.02]
velocity = [0.0, 0.0, -3.0]
"#,
        law("[\"sand\", \"sand\"]"),
        law("[\"sand\", \"steel\"]")
    ));
    fill_lattice(
        &mut s, "sand", 1e-3, 2.05e-3, [0.0; 3], [0.012; 3], 2e-5, 0.0, 216, 9,
    );
    s.simulation.dt_safety = dt_safety;
    let mut sim = sim_of(&s);
    let e0 = sim.energy();
    let mut worst = 0.0f64;
    let steps = (5e-3 / sim.dt()) as u64;
    for _ in 0..100 {
        sim.step(steps / 100).unwrap();
        let e = sim.energy();
        let scale = e0.stored().max(e.gravity_work.abs() + e.dissipated());
        worst = worst.max(e.balance.abs() / scale);
    }
    (sim, worst)
}

#[test]
fn energy_books_close_with_crushing_grains() {
    // No dashpot, no friction: the plastic work is the only dissipation.
    // Velocity Verlet's error is O(dt²) on each branch of the law.
    let (sim, worst) = run_books(1.0, 0.0, 0.0, 0.05);
    let (_, finer) = run_books(1.0, 0.0, 0.0, 0.025);
    let e = sim.energy();
    let total = e.stored() + e.dissipated();
    println!(
        "plastic, frictionless: {} steps of {:.3e} s: plastic work {:.4e} J of {total:.4e} J; worst relative balance {worst:.3e} (half dt {finer:.3e})",
        sim.step_count(),
        sim.dt(),
        e.damping
    );
    assert!(e.damping > 0.05 * total, "grains crushed: {}", e.damping);
    assert!(worst < 1e-3, "{worst}");
    assert!(finer < worst / 1.5 || finer < 1e-6, "{finer} vs {worst}");
    // Measured worst relative balance 2.2e-6 (dt_safety 0.05) and 4.2e-7
    // (0.025): second order; 1e-3 is a loose ceiling.
    // With dashpots, friction and gravity: the books of hertz-mindlin plus
    // the plastic work. Measured 1.0e-3 at dt_safety 0.05, under the elastic
    // law's level there (1.4e-3, projectile_conservation.rs). 2e-3 is the
    // ceiling: the tangential books with the stiffness rate of the wrong
    // curve while loading plastically (before session 3) gave 3.2e-3.
    let (sim, worst) = run_books(0.5, 0.5, -9.81, 0.05);
    let e = sim.energy();
    println!(
        "plastic, damped, friction, gravity: dissipated {:.4e} J (damping + plastic {:.3e}, friction {:.3e}); worst relative balance {worst:.3e}",
        e.dissipated(),
        e.damping,
        e.friction
    );
    assert!(e.friction > 0.0 && worst < 2e-3, "{worst}");
}

fn refused(text: &str) -> SceneError {
    Scene::from_toml_str(text, Some(Path::new("scene.toml"))).expect_err("refused")
}

#[test]
fn bad_yield_pressure_is_refused_with_line_and_key() {
    let text = |py: &str, model: &str| {
        format!(
            "[simulation]\nduration = 1.0\n\n[[materials]]\nname = \"al\"\nyoungs_modulus = 7e10\npoisson_ratio = 0.3\ndensity = 2700.0\n\n[[interactions]]\nmaterials = [\"al\", \"al\"]\n{model}\nrestitution = 1.0\nyield_pressure = {py}\n"
        )
    };
    for py in ["0.0", "-1.0e6", "inf"] {
        let e = refused(&text(py, "model = \"hertz-mindlin\""));
        let msg = e.to_string();
        assert_eq!(e.location().and_then(|l| l.line), Some(14), "{msg}");
        assert!(
            msg.contains("interactions[0].yield_pressure") && msg.contains("> 0"),
            "{msg}"
        );
    }
    let e = refused(&text(
        "1.0e8",
        "model = \"linear\"\nnormal_stiffness = 1e6\ntangential_stiffness = 2e5",
    ));
    let msg = e.to_string();
    assert_eq!(e.location().and_then(|l| l.line), Some(16), "{msg}");
    assert!(
        msg.contains("yield_pressure") && msg.contains("only for model \"hertz-mindlin\""),
        "{msg}"
    );
}
