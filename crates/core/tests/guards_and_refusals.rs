//! Every stability guard triggered (warning and abort), and a time step above
//! the stable limit refused with the limit named.

mod common;
use common::*;
use soilpen_core::scene::{ParticleSpec, Scene, TimeStepSpec};
use soilpen_core::{EngineError, Simulation};

/// Sand without gravity on one thread; the sand–sand law is `model` (its
/// `model = ...` line and parameters).
fn base(model: &str) -> Scene {
    scene_from(
        &(simulation(1.0, None, Some([0.0; 3]), 1)
            + &material("sand", 1.0e8, 0.3, 2650.0)
            + "[[interactions]]\nmaterials = [\"sand\", \"sand\"]\n"
            + model
            + "\n"),
    )
}

fn hertz() -> Scene {
    base("model = \"hertz-mindlin\"\nrestitution = 0.5")
}

fn particle(x: [f64; 3], v: [f64; 3]) -> ParticleSpec {
    ParticleSpec {
        position: x,
        velocity: v,
        angular_velocity: [0.0; 3],
        radius: 1e-3,
        material: "sand".into(),
    }
}

fn stability(r: Result<(), EngineError>) -> soilpen_core::StabilityError {
    match r {
        Err(EngineError::Stability(e)) => e,
        other => panic!("expected a stability abort, got {other:?}"),
    }
}

#[test]
fn overlap_warns_then_aborts() {
    let mut s = hertz();
    s.particles = vec![
        particle([0.0; 3], [0.0; 3]),
        particle([1.9e-3, 0.0, 0.0], [0.0; 3]),
    ];
    let mut sim = Simulation::new(&s, &case("")).unwrap();
    sim.step(1).unwrap();
    assert!(
        sim.warnings()[0].contains("overlap/radius"),
        "{:?}",
        sim.warnings()
    );
    s.particles[1].position[0] = 1.6e-3;
    let mut sim = Simulation::new(&s, &case("")).unwrap();
    let e = stability(sim.step(1));
    assert_eq!(e.quantity, "overlap/radius");
    assert_eq!((e.step, e.limit), (1, 0.3));
    assert!(
        e.particle.is_some() && e.message.contains("step 1"),
        "{}",
        e.message
    );
}

#[test]
fn skin_violation_warns_and_tunnelling_aborts() {
    let mut s = hertz();
    s.simulation.dt_safety = 0.9;
    s.particles = vec![
        particle([0.0; 3], [20.0, 0.0, 0.0]),
        particle([0.1, 0.0, 0.0], [0.0; 3]),
    ];
    let mut sim = Simulation::new(&s, &case("")).unwrap();
    sim.step(2).unwrap();
    assert!(
        sim.warnings()
            .iter()
            .any(|w| w.contains("skin violation") && w.contains("particle 0")),
        "{:?}",
        sim.warnings()
    );
    s.particles[0].velocity[0] = 400.0;
    let mut sim = Simulation::new(&s, &case("")).unwrap();
    let e = stability(sim.step(1));
    assert_eq!(
        (e.quantity.as_str(), e.particle),
        ("displacement per step", Some(0))
    );
}

#[test]
fn coincident_particles_abort_as_non_finite() {
    let mut s = hertz();
    s.particles = vec![particle([0.0; 3], [0.0; 3]), particle([0.0; 3], [0.0; 3])];
    let mut sim = Simulation::new(&s, &case("")).unwrap();
    let e = stability(sim.step(1));
    assert_eq!(e.quantity, "non-finite state");
    assert!(e.message.contains("non-finite velocity"), "{}", e.message);
}

#[test]
fn leaving_the_domain_removes_then_aborts() {
    let mut s = hertz();
    s.simulation.guards.domain = Some([-0.01, -0.01, -0.01, 0.01, 0.01, 0.01]);
    s.particles = vec![
        particle([0.0; 3], [5.0, 0.0, 0.0]),
        particle([0.0, 0.005, 0.0], [0.0; 3]),
        particle([0.0, -0.005, 0.0], [0.0; 3]),
    ];
    let mut sim = Simulation::new(&s, &case("")).unwrap();
    sim.step(2000).unwrap();
    assert!(
        sim.warnings()[0].contains("particle 0 left the domain"),
        "{:?}",
        sim.warnings()
    );
    assert_eq!(sim.velocities()[0], [0.0; 3]);
    assert!(
        sim.energy().balance.abs() < 1e-12,
        "removed energy is booked"
    );
    s.particles[1].velocity = [0.0, 5.0, 0.0];
    let mut sim = Simulation::new(&s, &case("")).unwrap();
    let e = stability(sim.step(2000));
    assert_eq!(e.quantity, "particles out of the domain");
}

#[test]
fn energy_growth_warns_and_aborts() {
    // An undamped linear spring stepped at 0.95 of its contact time is
    // unstable (ω dt ≈ 3 > 2): energy is created in the contact.
    let mut s = base("model = \"linear\"\nrestitution = 1.0\nnormal_stiffness = 100.0\ntangential_stiffness = 0.0");
    s.simulation.dt_safety = 0.95;
    s.simulation.guards.energy_growth_warn = 1e-3;
    s.simulation.guards.energy_growth_abort = 10.0;
    s.particles = vec![
        particle([0.0; 3], [0.05, 0.0, 0.0]),
        particle([2.0e-3, 0.0, 0.0], [0.0; 3]),
    ];
    let mut sim = Simulation::new(&s, &case("")).unwrap();
    let r = sim.step(2000);
    assert!(
        sim.warnings().iter().any(|w| w.contains("energy grew")),
        "{:?} {r:?}",
        sim.warnings()
    );
    assert!(r.is_ok(), "below the abort level the run goes on: {r:?}");
    s.simulation.guards.energy_growth_abort = 2e-3;
    let mut sim = Simulation::new(&s, &case("")).unwrap();
    let e = stability(sim.step(2000));
    assert_eq!(e.quantity, "energy growth", "{}", e.message);
}

#[test]
fn time_step_above_the_limit_is_refused_with_the_limit_named() {
    let mut s = hertz();
    s.particles = vec![
        particle([0.0; 3], [1.0, 0.0, 0.0]),
        particle([0.01, 0.0, 0.0], [0.0; 3]),
    ];
    s.simulation.dt = TimeStepSpec::Fixed(1e-3);
    match Simulation::new(&s, &case("")) {
        Err(EngineError::TimeStepTooLarge {
            given,
            limit,
            reason,
        }) => {
            assert_eq!(given, 1e-3);
            assert!(
                limit < 1e-4 && reason.contains("Rayleigh"),
                "{limit} {reason}"
            );
        }
        other => panic!("expected a refusal, got {:?}", other.map(|_| ())),
    }
    s.simulation.dt = TimeStepSpec::Auto;
    let sim = Simulation::new(&s, &case("")).unwrap();
    assert!(
        sim.dt_reason().starts_with("0.2 × Rayleigh time of sand"),
        "{}",
        sim.dt_reason()
    );
    // A fast impact is limited by the Hertz contact time instead.
    s.particles[0].velocity[0] = 200.0;
    let sim = Simulation::new(&s, &case("")).unwrap();
    assert!(
        sim.dt_reason().contains("Hertz contact time at 400"),
        "{}",
        sim.dt_reason()
    );
}

#[test]
fn frictionless_scene_builds_no_rotation() {
    let mut s = hertz();
    s.particles = vec![particle([0.0; 3], [1.0, 0.0, 0.0])];
    let sim = Simulation::new(&s, &case("")).unwrap();
    assert!(!sim.integrates_rotation());
}

#[test]
fn cylinder_wall_reflects_elastically() {
    let mut s = scene_from(
        &("[simulation]\nduration = 1.0\ndt_safety = 0.05\ngravity = [0.0, 0.0, 0.0]\nthreads = 1\n"
            .to_string()
            + &material("sand", 1.0e8, 0.3, 2650.0)
            + &material("rigid", 1.0e20, 0.3, 1.0)
            + &hertz_mindlin_default_friction("sand", "sand", 1.0)
            + &hertz_mindlin_default_friction("sand", "rigid", 1.0)
            + r#"[[walls]]
type = "cylinder"
point = [0.0, 0.0, 0.0]
axis = [0.0, 0.0, 1.0]
radius = 0.005
material = "rigid"
"#),
    );
    s.particles = vec![particle([0.0; 3], [1.0, 0.0, 0.3])];
    let mut sim = Simulation::new(&s, &case("")).unwrap();
    sim.step((0.006 / sim.dt()) as u64).unwrap();
    let v = sim.velocities()[0];
    assert!(
        (v[0] + 1.0).abs() < 1e-6 && (v[2] - 0.3).abs() < 1e-12,
        "{v:?}"
    );
    assert!(sim.positions()[0][0].abs() < 0.005);
}

#[test]
fn an_auto_step_above_the_stable_limit_is_warned_about() {
    // Rayleigh limits this pair; the stable limit is 0.3 of it, so
    // dt_safety 0.9 gives 3 × the stable limit, and 0.2 none.
    let mut s = hertz();
    s.particles = vec![
        particle([0.0; 3], [0.1, 0.0, 0.0]),
        particle([0.1, 0.0, 0.0], [0.0; 3]),
    ];
    s.simulation.dt_safety = 0.9;
    let sim = Simulation::new(&s, &case("")).unwrap();
    let (limit, _) = sim.dt_limit();
    let w: Vec<_> = sim
        .warnings()
        .iter()
        .filter(|w| w.contains("stable limit"))
        .collect();
    assert_eq!(w.len(), 1, "{:?}", sim.warnings());
    assert!(
        w[0].contains(&format!("{:.2} ×", sim.dt() / limit)),
        "{}",
        w[0]
    );
    s.simulation.dt_safety = 0.2;
    let sim = Simulation::new(&s, &case("")).unwrap();
    assert!(
        sim.dt() <= sim.dt_limit().0,
        "{} > {}",
        sim.dt(),
        sim.dt_limit().0
    );
    assert!(sim.warnings().is_empty(), "{:?}", sim.warnings());
}
