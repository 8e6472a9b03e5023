//! Grain crushing into fragments (`[[crushing]] fragments = "split"`,
//! `crates/core/src/crushing.rs`, `crushing/siblings.rs`).
//!
//! References: conservation of mass, momentum and volume (exact by
//! construction, to rounding); the energy books (a split releases stored
//! spring energy and changes the kinetic energy by what is booked, so the
//! balance stays at the integration error of the same collision without
//! crushing); an elastic head-on collision of equal spheres (they exchange
//! velocities) for the siblings once they have been apart; the Rayleigh and
//! Hertz times ∝ radius at a fixed density for the step.

mod common;
use common::grain_pair::*;
use common::*;
use soilpen_core::checkpoint::CheckpointFile;
use soilpen_core::scene::Scene;
use soilpen_core::{EngineError, Simulation};
use std::path::Path;

/// The crushing block of `sand` with fragments `"split"`.
fn split_rule(strength: f64, floor: f64) -> String {
    format!(
        "[[crushing]]\nmaterial = \"sand\"\nstrength = {strength:?}\n\
         fragments = \"split\"\nmin_radius_ratio = {floor:?}\n\n"
    )
}

/// Two sand grains (r = 5 mm) meeting head on at ±50 m/s, offset
/// sideways by `offset`, without gravity; laws (friction, restitution).
fn collision(crushing: &str, (friction, restitution): (f64, f64), offset: f64) -> String {
    simulation(4.0e-5, None, Some([0.0, 0.0, 0.0]), 1)
        .replace("duration", "dt_safety = 0.05\nduration")
        + &material("sand", E, NU, RHO)
        + &hertz_mindlin("sand", "sand", restitution, friction)
        + crushing
        + &particle([-1.0002 * R, -offset, 0.0], [V, 0.0, 0.0], R, "sand")
        + &particle([1.0002 * R, offset, 0.0], [-V, 0.0, 0.0], R, "sand")
}

fn assemble(text: &str) -> Simulation {
    let scene = Scene::from_toml_str(text, None).expect("scene parses");
    Simulation::new(&scene, Path::new(".")).expect("simulation assembles")
}

fn run(text: &str) -> Simulation {
    let mut sim = assemble(text);
    sim.run().expect("runs");
    sim
}

/// σ_c at which a grain crushes at 0.3 of the collision's Hertz peak force.
fn weak() -> f64 {
    0.3 * hertz_peak_force() / (4.0 * R * R)
}

#[test]
fn split_collisions_keep_mass_momentum_volume_and_the_books() {
    let m0 = 2.0 * RHO * 4.0 / 3.0 * std::f64::consts::PI * R.powi(3);
    let e0 = input_energy();
    // Elastic frictionless head-on, damped oblique sliding: each against
    // the same collision without crushing (σ_c 1e30).
    for (laws, offset) in [((0.0, 1.0), 0.0), ((0.5, 0.5), 0.5 * R)] {
        let with = run(&collision(&split_rule(weak(), 0.5), laws, offset));
        let without = run(&collision(&split_rule(1e30, 0.5), laws, offset));
        let n = with.particle_count();
        assert!(with.crush_events() >= 4, "{}", with.crush_events());
        assert_eq!(
            n as u64,
            2 + with.crush_events(),
            "one new particle per split"
        );
        // Floor 0.5: three generations at most (0.794, 0.630, 0.500 r).
        assert!(with.radii().iter().all(|&r| r >= 0.5 * R * (1.0 - 1e-12)));
        let m: f64 = with.masses().iter().sum();
        assert!((m - m0).abs() <= 1e-15 * m0, "mass {m} vs {m0}");
        // Opposite momenta of 1.39 kg·m/s: the sum stays at round-off.
        let p = momentum(&with);
        assert!(p.iter().all(|x| x.abs() < 1e-12), "{p:?}");
        // Volume: Σ r³ kept to the rounding of 2^(-1/3) cubed per split.
        let vol: f64 = with.radii().iter().map(|r| r.powi(3)).sum();
        assert!((vol - 2.0 * R.powi(3)).abs() < 1e-12 * R.powi(3), "{vol:e}");
        let (a, b) = (with.energy(), without.energy());
        assert!(a.crushing > 0.0, "stored energy was released and booked");
        let extra = (a.balance - b.balance).abs() / e0;
        println!(
            "laws {laws:?}: {} splits, {n} particles, balance {:.3e} / {:.3e} of the input with / without, crushing {:.3e} J",
            with.crush_events(),
            a.balance / e0,
            b.balance / e0,
            a.crushing
        );
        // As for the lump model (crushing.rs): the release is booked
        // exactly and the contacts are re-evaluated after the change, so
        // what is left is velocity Verlet's error across each change.
        assert!(extra < 1e-3, "extra balance error {extra:.3e} of the input");
    }
}

/// Sand grain S at the origin at rest, pressed by an uncrushable rock
/// grain R from −x (overlap 1 % of r: S splits at the first step, along x;
/// floor 0.7 r: its fragments cannot split again), frictionless and
/// elastic, no gravity; a rock wall at x = 15 mm sends the pushed fragment
/// back into its sibling.
fn siblings_scene() -> String {
    let delta = 0.01 * R;
    let e_star = E / (2.0 * (1.0 - NU * NU));
    let force = 4.0 / 3.0 * e_star * (0.5 * R).sqrt() * delta.powf(1.5);
    simulation(6.0e-2, None, Some([0.0, 0.0, 0.0]), 1)
        + &material("sand", E, NU, RHO)
        + &material("rock", E, NU, RHO)
        + &hertz_mindlin("sand", "sand", 1.0, 0.0)
        + &hertz_mindlin("sand", "rock", 1.0, 0.0)
        + &hertz_mindlin("rock", "rock", 1.0, 0.0)
        + &split_rule(0.5 * force / (4.0 * R * R), 0.7)
        + &plane_wall([0.015, 0.0, 0.0], [-1.0, 0.0, 0.0], "rock")
        + &particle([0.0; 3], [0.0; 3], R, "sand")
        + &particle([-(2.0 * R - delta), 0.0, 0.0], [0.0; 3], R, "rock")
}

fn distance(x: &[[f64; 3]], a: usize, b: usize) -> f64 {
    (0..3)
        .map(|k| (x[a][k] - x[b][k]).powi(2))
        .sum::<f64>()
        .sqrt()
}

#[test]
fn siblings_do_not_interact_while_overlapping_and_do_once_apart() {
    let mut sim = assemble(&siblings_scene());
    while sim.crush_events() == 0 {
        sim.step(1).expect("steps");
    }
    assert_eq!((sim.crush_events(), sim.particle_count()), (1, 3));
    assert_eq!(sim.sibling_pairs(), 1);
    let r_f = sim.radii()[0];
    // The fragment nearer R (driven through its sibling) and the other.
    let x = sim.positions();
    let (near, far) = if x[0][0] < x[2][0] { (0, 2) } else { (2, 0) };
    let v_far = sim.velocities()[far];
    let mut overlapping_steps = 0;
    while distance(&sim.positions(), near, far) < 2.0 * r_f {
        // No force between the overlapping siblings: the far one drifts at
        // the velocity it was born with, to the last bit.
        assert_eq!(sim.velocities()[far], v_far, "step {}", sim.step_count());
        assert_eq!(sim.sibling_pairs(), 1);
        sim.step(1).expect("steps");
        overlapping_steps += 1;
    }
    let v_pass = sim.velocities()[near][0];
    println!(
        "siblings overlapped for {overlapping_steps} steps (dt {:.3e} s); the driven one passed at {v_pass:.4} m/s",
        sim.dt()
    );
    assert!(overlapping_steps > 100, "a real passage");
    assert!(v_pass > 10.0 * v_far[0].abs(), "driven through");
    assert_eq!(sim.sibling_pairs(), 0, "released once apart");
    // Until the driven one, back from the wall, has hit its sibling and
    // left it (or the run ends).
    let hit = |s: &Simulation| {
        s.velocities()[far][0] < -0.5 * v_pass && distance(&s.positions(), near, far) >= 2.0 * r_f
    };
    while !hit(&sim) && sim.time() < sim.duration() {
        sim.step(1).expect("steps");
    }
    // It bounced off the wall (−v_pass) and met its sibling (still at its
    // birth velocity) again, now as an ordinary pair: an elastic head-on
    // collision of equal spheres exchanges their velocities (Hertz without damping; 1 % covers the
    // discrete impulses of the wall and of the pair at this step, each
    // within 0.1 % of Hertz in chung_ooi.rs).
    let v = sim.velocities();
    println!("end: near {:?}, far {:?} m/s", v[near], v[far]);
    assert!(rel(-v[far][0], v_pass) < 1e-2, "{} vs {v_pass}", v[far][0]);
    assert!(
        rel(v[near][0], v_far[0]) < 1e-2,
        "{} vs {}",
        v[near][0],
        v_far[0]
    );
    assert_eq!(sim.crush_events(), 1);
}

/// Sand in a steel box (common scene), a rigid sphere at 20 m/s into it,
/// grains of 1 mm crushing at 1 MPa (4 N) into fragments; assembled.
fn jostled_bed_at_start(threads: usize) -> Simulation {
    let text = simulation(4.0e-4, None, None, threads)
        + &rolling_sand_in_steel_box(Some(0.05))
        + &split_rule(1.0e6, 0.5)
        + &rigid_sphere("steel", 0.01, [0.015, 0.015, 0.0225], [0.0, 0.0, -20.0]);
    let mut s = scene_from(&text);
    s.simulation.guards.overlap_abort = 0.9;
    fill_jostled_box(&mut s, 1500);
    Simulation::new(&s, Path::new(".")).expect("assembles")
}

/// [`jostled_bed_at_start`] run to its end.
fn jostled_bed(threads: usize) -> Simulation {
    let mut sim = jostled_bed_at_start(threads);
    sim.run().expect("runs");
    sim
}

#[test]
fn splits_are_bit_identical_on_one_and_two_threads() {
    let (one, two) = (jostled_bed(1), jostled_bed(2));
    println!(
        "{} splits, {} particles, {} sibling pairs left",
        one.crush_events(),
        one.particle_count(),
        one.sibling_pairs()
    );
    assert!(one.crush_events() > 10, "{}", one.crush_events());
    assert!(one.particle_count() > 1500 + 10);
    assert_same_run(&one, &two);
    // The books close with hundreds of splits, the projectile's reaction
    // and the damping corrections included: the balance stays at the
    // integration error of the damped, frictional bed (measured: 9.0e-5 of
    // the sphere's 6.6 J with splits, 8.5e-5 with the lump model on the same
    // bed). 1e-3 leaves room for step-size effects, not for a lost or
    // doubled term: the crushing book of one split is itself ~1e-3 of it.
    let e = one.energy();
    let input = 0.5 * 7850.0 * (4.0 / 3.0) * std::f64::consts::PI * 1e-6 * 400.0;
    println!("balance {:e} J of {input:e} J", e.balance);
    assert!(e.balance.abs() < 1e-3 * input, "{e:?}");
}

#[test]
fn a_split_run_resumes_from_a_checkpoint_bit_for_bit() {
    // Checkpointed while the particle count has grown and sibling pairs are
    // still kept apart, restored into a fresh 2-thread simulation of the
    // same scene: it must end exactly as the uninterrupted 1-thread run,
    // with splits before and after the checkpoint.
    let whole = jostled_bed(1);
    let mut first = jostled_bed_at_start(1);
    first.step(whole.step_count() * 2 / 5).expect("steps");
    let (n, splits, pairs) = (
        first.particle_count(),
        first.crush_events(),
        first.sibling_pairs(),
    );
    let bytes = first
        .checkpoint()
        .expect("split runs checkpoint")
        .to_bytes();
    let mem = Path::new("mem");
    let back = CheckpointFile::from_bytes(&bytes, mem).expect("reads back");
    let mut second = jostled_bed_at_start(2);
    second.restore(&back, mem).expect("restores");
    assert!(second.checkpoint().expect("again").to_bytes() == bytes);
    second.run().expect("runs on");
    println!(
        "checkpoint at step {}: {n} particles, {splits} splits, {pairs} sibling pairs; end: {} splits",
        first.step_count(),
        whole.crush_events()
    );
    assert!(n > 1500 && pairs > 0, "grown, with siblings kept apart");
    assert!(
        whole.crush_events() > splits,
        "splits after the checkpoint too"
    );
    assert_same_run(&whole, &second);
}

/// Two runs of one split scene ended in the same state, bit for bit: step,
/// splits, particles, siblings, the particles' motion and radii, the books
/// and the projectile.
fn assert_same_run(a: &Simulation, b: &Simulation) {
    assert_eq!(a.step_count(), b.step_count());
    assert_eq!(a.crush_events(), b.crush_events());
    assert_eq!(a.particle_count(), b.particle_count());
    assert_eq!(a.sibling_pairs(), b.sibling_pairs());
    assert_eq!(a.positions(), b.positions());
    assert_eq!(a.velocities(), b.velocities());
    assert_eq!(a.angular_velocities(), b.angular_velocities());
    assert_eq!(a.radii(), b.radii());
    assert_eq!(a.energy(), b.energy());
    assert_eq!(a.projectile_state(), b.projectile_state());
}

#[test]
fn the_step_holds_for_the_smallest_fragment() {
    // Two grains: the Hertz and Rayleigh times scale with the radius at a
    // fixed density, so the split scene's auto step is the floor ratio
    // (0.5) times the lump scene's.
    let split = assemble(&collision(&split_rule(weak(), 0.5), (0.0, 1.0), 0.0));
    let lump_rule = split_rule(weak(), 0.5).replace("fragments = \"split\"\n", "");
    let lump = assemble(&collision(&lump_rule, (0.0, 1.0), 0.0));
    println!(
        "dt {:e} / {:e}: {}",
        split.dt(),
        lump.dt(),
        split.dt_reason()
    );
    assert!(rel(split.dt() / lump.dt(), 0.5) < 1e-12);
    assert!(split.dt_reason().contains("smallest crushing fragments"));
    // A fixed step the initial grains allow but the fragments do not.
    let (limit, _) = split.dt_limit();
    let fixed = collision(&split_rule(weak(), 0.5), (0.0, 1.0), 0.0)
        .replace("dt_safety = 0.05", &format!("dt = {:?}", 1.5 * limit));
    let scene = Scene::from_toml_str(&fixed, None).expect("parses");
    let err = Simulation::new(&scene, Path::new("."))
        .err()
        .expect("refused");
    assert!(matches!(err, EngineError::TimeStepTooLarge { .. }), "{err}");
    assert!(
        err.to_string().contains("smallest crushing fragments"),
        "{err}"
    );
}

#[test]
fn a_bad_fragments_value_is_refused_with_the_key() {
    let good = collision(&split_rule(weak(), 0.5), (0.0, 1.0), 0.0);
    let bad = good.replace("fragments = \"split\"", "fragments = \"dust\"");
    let err = Scene::from_toml_str(&bad, None).expect_err("refused");
    let msg = err.to_string();
    assert!(msg.contains("crushing[0].fragments"), "{msg}");
    assert!(msg.contains("lump") && msg.contains("split"), "{msg}");
    // `radius_ratio` belongs to the lump model: with split it is refused,
    // not silently ignored.
    let ratio = good.replace(
        "fragments = \"split\"",
        "fragments = \"split\"\nradius_ratio = 0.7",
    );
    let err = Scene::from_toml_str(&ratio, None).expect_err("refused");
    let msg = err.to_string();
    assert!(msg.contains("crushing[0].radius_ratio"), "{msg}");
    assert!(msg.contains("not read with fragments = \"split\""), "{msg}");
}

#[test]
fn a_fine_split_floor_at_a_coarse_auto_step_is_warned_about() {
    // More than three generations (floor < 0.5) at dt_safety above 0.1: the
    // configuration whose books drifted in docs/koyanagi.md.
    let at = |floor: f64, safety: f64| {
        let text = collision(&split_rule(weak(), floor), (0.0, 1.0), 0.0)
            .replace("dt_safety = 0.05", &format!("dt_safety = {safety:?}"));
        assemble(&text).warnings().to_vec()
    };
    let warned = at(0.25, 0.2);
    let note = warned.iter().find(|w| w.contains("crushing[0]"));
    assert!(
        note.is_some_and(|w| w.contains("min_radius_ratio") && w.contains("dt_safety")),
        "{warned:?}"
    );
    for quiet in [at(0.5, 0.2), at(0.25, 0.1)] {
        assert!(
            !quiet.iter().any(|w| w.contains("crushing[0]")),
            "{quiet:?}"
        );
    }
}
