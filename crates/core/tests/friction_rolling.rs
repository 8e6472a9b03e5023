//! Against analytic solutions: a sphere launched sliding on a plane (slides
//! until v = 5/7 v0 at t = 2 v0/(7 μ g)); rolling resistance, constant torque
//! and spring–dashpot (deceleration 5/7 μ_r g, stop at t = 7 v0/(5 μ_r g)).

mod common;
use common::*;

const G: f64 = 9.81;

/// [`soft_steel_on_plane`] with `extra` lines in the steel–steel law.
fn plane_scene(extra: &str) -> soilpen_core::scene::Scene {
    scene_from(&soft_steel_on_plane(extra))
}

fn resting_sphere(s: &mut soilpen_core::scene::Scene, r: f64, v: [f64; 3], w: [f64; 3]) {
    // Start at the static Hertz overlap so there is no bounce.
    let e = 2.0e9 / (2.0 * (1.0 - 0.09));
    let m = 7800.0 * 4.0 / 3.0 * std::f64::consts::PI * r.powi(3);
    let d = (3.0 * m * G / (4.0 * e * r.sqrt())).powf(2.0 / 3.0);
    s.particles.push(soilpen_core::scene::ParticleSpec {
        position: [0.0, 0.0, r - d],
        velocity: v,
        angular_velocity: w,
        radius: r,
        material: "steel".into(),
    });
}

#[test]
fn sliding_sphere_rolls_at_five_sevenths() {
    let (mu, v0, r) = (0.3, 1.0, 0.005);
    let mut s = plane_scene(&format!("friction = {mu}"));
    resting_sphere(&mut s, r, [v0, 0.0, 0.0], [0.0; 3]);
    let mut sim = sim(&s);
    let t_slide = 2.0 * v0 / (7.0 * mu * G);
    // Slip speed v - ωR over time: find when it reaches zero.
    let mut t_stick = None;
    while sim.time() < 2.0 * t_slide {
        sim.step(10).unwrap();
        let slip = sim.velocities()[0][0] - sim.angular_velocities()[0][1] * r;
        if t_stick.is_none() && slip < 1e-4 * v0 {
            t_stick = Some(sim.time());
        }
    }
    let v = sim.velocities()[0][0];
    let t = t_stick.expect("sliding ends");
    println!(
        "sliding: v_end/v0 = {:.6} (5/7 = {:.6}), stick at {t:.6e} s (analytic {t_slide:.6e} s), rebuilds {}",
        v / v0,
        5.0 / 7.0,
        sim.rebuild_count()
    );
    assert!(rel(v, 5.0 / 7.0 * v0) < 2e-3, "{v}");
    assert!(rel(t, t_slide) < 1e-2, "{t}");
}

#[test]
fn rolling_resistance_decelerates_at_five_sevenths_mu_r_g() {
    let (mu_r, v0, r) = (0.05, 0.2, 0.005);
    for model in ["constant", "spring-dashpot"] {
        let mut s = plane_scene(&format!(
            "friction = 0.5\nrolling_friction = {mu_r}\nrolling_model = \"{model}\""
        ));
        resting_sphere(&mut s, r, [v0, 0.0, 0.0], [0.0, v0 / r, 0.0]);
        let mut sim = sim(&s);
        let a = 5.0 / 7.0 * mu_r * G;
        let t_stop = v0 / a;
        // Deceleration measured between 20 % and 60 % of the stopping time.
        let (t1, t2) = (0.2 * t_stop, 0.6 * t_stop);
        let n1 = (t1 / sim.dt()).round() as u64;
        sim.step(n1).unwrap();
        let v1 = sim.velocities()[0][0];
        let n2 = (t2 / sim.dt()).round() as u64 - n1;
        sim.step(n2).unwrap();
        let v2 = sim.velocities()[0][0];
        let decel = (v1 - v2) / (n2 as f64 * sim.dt());
        let n3 = (0.6 * t_stop / sim.dt()).round() as u64;
        sim.step(n3).unwrap();
        let v_end = sim.velocities()[0][0];
        let e = sim.energy();
        println!(
            "{model}: deceleration {decel:.6} m/s² (analytic {a:.6}), v at 1.2 t_stop {v_end:.2e} m/s, rolling dissipation {:.4e} J (initial KE {:.4e} J), balance {:.2e} J",
            e.rolling, e.stored() + e.dissipated() - e.gravity_work, e.balance
        );
        assert!(rel(decel, a) < 0.01, "{model}: {decel} vs {a}");
        assert!(v_end.abs() < 0.01 * v0, "{model}: still rolling at {v_end}");
    }
}
