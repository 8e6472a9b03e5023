//! Grain crushing (`[[crushing]]`, `crates/core/src/crushing.rs`).
//!
//! References: Hertz's peak force of a head-on impact (the crushing
//! criterion's threshold against an analytic load), conservation of mass
//! and momentum (exact by construction), and the energy books: a crush
//! releases stored spring energy, which is booked, so the balance must stay
//! at the integration error of the same collision without crushing.

mod common;
use common::grain_pair::*;
use common::*;
use soilpen_core::scene::Scene;
use soilpen_core::Simulation;
use std::path::Path;

/// Two sand grains (r = 5 mm) meeting head on at ±50 m/s without gravity,
/// elastic and frictionless unless `friction` is given, with a crushing rule
/// of `strength` and `ratio` (floor: 0.5 of the initial radius).
fn scene_text(strength: f64, ratio: f64, friction: f64, offset: f64) -> String {
    damped_scene_text(strength, ratio, (friction, 1.0), offset, 0.1)
}

/// [`scene_text`] with a restitution (`laws`: friction, restitution) and
/// the `dt_safety` of the step.
fn damped_scene_text(
    strength: f64,
    ratio: f64,
    (friction, restitution): (f64, f64),
    offset: f64,
    dt_safety: f64,
) -> String {
    simulation(4.0e-5, None, Some([0.0, 0.0, 0.0]), 1)
        .replace("duration", &format!("dt_safety = {dt_safety:?}\nduration"))
        + &material("sand", E, NU, RHO)
        + &hertz_mindlin("sand", "sand", restitution, friction)
        + &format!(
            "[[crushing]]\nmaterial = \"sand\"\nstrength = {strength:?}\n\
             radius_ratio = {ratio:?}\nmin_radius_ratio = 0.5\n\n"
        )
        + &particle([-1.0002 * R, -offset, 0.0], [V, 0.0, 0.0], R, "sand")
        + &particle([1.0002 * R, offset, 0.0], [-V, 0.0, 0.0], R, "sand")
}

fn run(text: &str) -> Simulation {
    let scene = Scene::from_toml_str(text, None).expect("scene parses");
    let mut sim = Simulation::new(&scene, Path::new(".")).expect("simulation assembles");
    sim.run().expect("runs");
    sim
}

#[test]
fn a_grain_crushes_only_when_its_contact_force_passes_sigma_d_squared() {
    let f_max = hertz_peak_force();
    let d2 = (2.0 * R) * (2.0 * R);
    // The threshold 5 % above the analytic peak force: no crush (the
    // discrete peak is within 0.1 % of Hertz at this step, chung_ooi.rs).
    let calm = run(&scene_text(1.05 * f_max / d2, 0.8, 0.0, 0.0));
    assert_eq!(calm.crush_events(), 0);
    // 5 % below it: both grains crush once the force passes the threshold.
    let crushed = run(&scene_text(0.95 * f_max / d2, 0.8, 0.0, 0.0));
    assert!(crushed.crush_events() >= 2, "{}", crushed.crush_events());
    let r = crushed.radii();
    assert!(r.iter().all(|&x| x < R), "{r:?}");
}

#[test]
fn crushing_in_contact_adds_nothing_to_the_collision_s_energy_error() {
    // Frictionless head-on, crushing in contact many times (ratio 0.995:
    // the contact stays closed), against the same collision without.
    let sigma = 0.3 * hertz_peak_force() / (4.0 * R * R);
    let with = run(&scene_text(sigma, 0.995, 0.0, 0.0));
    let without = run(&scene_text(1e30, 0.995, 0.0, 0.0));
    assert!(with.crush_events() >= 10, "{}", with.crush_events());
    let (e_with, e_without) = (with.energy(), without.energy());
    assert!(e_with.crushing > 0.0, "stored energy was released");
    let e0 = input_energy();
    println!(
        "balance with / without crushing: {:.3e} / {:.3e} J (input {e0:.3} J), crushing {:.3e} J, {} events",
        e_with.balance,
        e_without.balance,
        e_with.crushing,
        with.crush_events()
    );
    // The release is booked exactly and the contact forces are re-evaluated
    // at the new radii for the next kick; what is left is the integrator's
    // own error across each change (measured 3.9e-4 of the input over 24
    // crushes; without the re-evaluation it is 1.2e-1). 1e-3 bounds it.
    let extra = (e_with.balance - e_without.balance).abs() / e0;
    assert!(extra < 1e-3, "extra balance error {extra:.3e} of the input");
}

#[test]
fn crushing_keeps_mass_and_momentum_and_the_books_within_one_percent() {
    // Frictional and oblique: the grains slide and spin up while crushing.
    let sigma = 0.3 * hertz_peak_force() / (4.0 * R * R);
    let sim = run(&scene_text(sigma, 0.8, 0.5, 0.2 * R));
    assert!(sim.crush_events() >= 2, "{}", sim.crush_events());
    let m0 = 2.0 * RHO * 4.0 / 3.0 * std::f64::consts::PI * R.powi(3);
    let m: f64 = sim.masses().iter().sum();
    assert!((m - m0).abs() <= 1e-15 * m0, "mass {m} vs {m0}");
    // Opposite momenta of 1.39 kg·m/s each: the sum stays at round-off.
    let p = momentum(&sim);
    assert!(p.iter().all(|x| x.abs() < 1e-12), "{p:?}");
    // The bound on the books: 1 % of the input.
    let b = sim.energy().balance.abs() / input_energy();
    println!(
        "oblique frictional: balance {b:.3e} of the input, {} events",
        sim.crush_events()
    );
    assert!(b < 0.01, "{b}");
}

#[test]
fn a_damped_sliding_collision_closes_its_books_with_and_without_crushing() {
    // Oblique (offset r/2), friction 0.5, restitution 0.5: the contact
    // slides under a cap that the normal dashpot raises, and the spring is
    // reset to the capped total, so its first and last steps, where δ
    // changes by a large fraction within one step, hold a large spring.
    // Booking the Mindlin stiffness change as the rate `½ Ṡ |ξ|² dt` left
    // −6.7e-3 / −7.7e-3 of the input (without / with crushing) at
    // dt_safety 0.025 and the same at 0.05 and 0.0125: an error that does
    // not fall with the step (the crushing column's 2–3 %). Booked exactly
    // over the step (`contact/friction.rs`), the same collision without
    // crushing gives 9.3e-4, 7.0e-5, 1.0e-4 at dt_safety 0.05 / 0.025 /
    // 0.0125 (velocity Verlet's own error, converged), with crushing
    // 3.3e-5, 2.2e-5, 1.4e-5. 1e-3 at 0.025 is ten times the converged
    // error of the scene without crushing and seven times below the old
    // booking's plateau.
    let sigma = 0.3 * hertz_peak_force() / (4.0 * R * R);
    for (strength, crushes) in [(sigma, true), (1e30, false)] {
        let sim = run(&damped_scene_text(
            strength,
            0.8,
            (0.5, 0.5),
            0.5 * R,
            0.025,
        ));
        assert_eq!(sim.crush_events() >= 2, crushes, "{}", sim.crush_events());
        let e = sim.energy();
        assert!(e.friction.abs() > 1e-3 * input_energy(), "the contact slid");
        let b = e.balance / input_energy();
        println!(
            "damped oblique, crushing {crushes}: balance {b:.3e} of the input, friction {:.3e} J",
            e.friction
        );
        assert!(b.abs() < 1e-3, "crushing {crushes}: balance {b:.3e}");
    }
}

#[test]
fn bad_crushing_entries_are_refused_with_the_key() {
    let good = scene_text(3.2e7, 0.5, 0.0, 0.0);
    for (from, to, key) in [
        (
            "\nradius_ratio = 0.5",
            "\nradius_ratio = 1.5",
            "crushing[0].radius_ratio",
        ),
        (
            "strength = 32000000.0",
            "strength = -1.0",
            "crushing[0].strength",
        ),
        (
            "min_radius_ratio = 0.5",
            "min_radius_ratio = 0.0",
            "crushing[0].min_radius_ratio",
        ),
        (
            "material = \"sand\"\nstrength",
            "material = \"clay\"\nstrength",
            "crushing[0].material",
        ),
    ] {
        assert!(good.contains(from), "{from}");
        let text = good.replace(from, to);
        let err = Scene::from_toml_str(&text, None)
            .err()
            .unwrap_or_else(|| panic!("{to} accepted"))
            .to_string();
        assert!(err.contains(key), "{to}: {err}");
    }
    let unknown = good.replace(
        "\nradius_ratio = 0.5",
        "\nradius_ratio = 0.5\nfragments = 8",
    );
    let err = Scene::from_toml_str(&unknown, None).expect_err("unknown key refused");
    assert!(err.to_string().contains("fragments"), "{err}");
}
