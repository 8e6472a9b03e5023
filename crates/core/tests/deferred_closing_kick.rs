//! Inside one `Simulation::step(n)` call the closing half-kick of a step
//! is left to the next step's opening pass (one pass over the particles
//! fewer), or both run in the contact pass, block by block. `step(1)` never defers it (its step is the call's last), so `n`
//! calls of `step(1)` are the reference: the state must agree bit for bit,
//! after a run and after a guard abort in the middle of a call.

mod common;
use common::*;
use soilpen_core::contact::PassTiming;
use soilpen_core::scene::{ParticleSpec, Scene};
use soilpen_core::{EngineError, Simulation};

/// Positions, velocities, spins and the energy books, as bits.
fn state(sim: &Simulation) -> Vec<u64> {
    let e = sim.energy();
    motion(sim)
        .into_iter()
        .chain([e.elastic, e.balance].map(f64::to_bits))
        .collect()
}

/// [`state`] but the stored elastic energy (and so the balance), which a
/// step sums only on energy checks and at the end of a call: after an
/// abort inside a call it may date from an earlier step.
fn motion(sim: &Simulation) -> Vec<u64> {
    let e = sim.energy();
    let v3 = [sim.positions(), sim.velocities(), sim.angular_velocities()];
    v3.iter()
        .flatten()
        .flatten()
        .chain(&[
            e.kinetic,
            e.rotational,
            e.damping,
            e.friction,
            e.gravity_work,
        ])
        .map(|x| x.to_bits())
        .collect()
}

/// A settling lattice of `grains` in an open box, on `threads` threads:
/// `law` is the sand–sand interaction block.
fn lattice_scene(law: &str, grains: usize, threads: usize) -> Scene {
    let text = simulation(1.0, Some(2.0e-6), None, threads)
        + &material("sand", 1.0e8, 0.3, 2650.0)
        + law
        + &open_box([0.03, 0.03, 0.1], "sand");
    let mut s = scene_from(&text);
    let (lo, hi) = ([0.0; 3], [0.03, 0.03, 0.05]);
    fill_lattice(&mut s, "sand", 1e-3, 2.1e-3, lo, hi, 1e-4, 0.5, grains, 5);
    s
}

/// `steps` steps in one call and in calls of one step agree bit for bit.
fn one_call_agrees_with_single_steps(s: &Scene, steps: u64) {
    let mut whole = sim(s);
    whole.step(steps).unwrap();
    let mut single = sim(s);
    for _ in 0..steps {
        single.step(1).unwrap();
    }
    assert_eq!(whole.step_count(), steps);
    assert!(whole.contact_count() > 0, "the grains should touch");
    // The call ran its steps fused with the next opening (not the energy
    // checks, every 16th, nor the last); single steps never do.
    let fusing = (1..steps).filter(|k| k % 16 != 0).count() as u64;
    assert_eq!(whole.fused_steps(), fusing);
    assert_eq!(single.fused_steps(), 0);
    assert!(
        state(&whole) == state(&single),
        "one call of {steps} steps differs from {steps} calls of one"
    );
}

/// Friction and rolling resistance: the spins are kicked too (the rolling
/// class takes the scalar kernel).
#[test]
fn a_rolling_bed_in_one_call_equals_single_steps() {
    let law = with_rolling(&hertz_mindlin("sand", "sand", 0.5, 0.5), 0.1, None);
    // Three threads: a range's first blocks are opened after the pass.
    for threads in [1, 2, 3] {
        one_call_agrees_with_single_steps(&lattice_scene(&law, 600, threads), 400);
    }
}

/// Hertz–Mindlin with Coulomb friction and no rolling (the wide kernel's
/// class where the processor has AVX-512).
#[test]
fn a_frictional_bed_in_one_call_equals_single_steps() {
    let law = hertz_mindlin("sand", "sand", 0.5, 0.5);
    one_call_agrees_with_single_steps(&lattice_scene(&law, 600, 1), 400);
    // Eight blocks on three threads: blocks opened in the pass and after it.
    one_call_agrees_with_single_steps(&lattice_scene(&law, 2000, 3), 200);
}

/// On three threads every step's pass runs in three ranges and is timed,
/// each range inside its pass (so the sums keep `wall ≥ busiest ≥ mean`);
/// on one thread nothing is timed.
#[test]
fn passes_in_several_ranges_are_timed_and_one_range_is_not() {
    let law = hertz_mindlin("sand", "sand", 0.5, 0.5);
    let mut three = sim(&lattice_scene(&law, 2000, 3));
    three.step(40).unwrap();
    let t = three.pass_timing();
    // The forces at the start, then each step's (fused or not).
    assert_eq!(t.passes, 41);
    assert!(t.mean > 0.0, "{t:?}");
    // (`mean` is a sum divided by three: within rounding of the largest.)
    assert!(t.busiest >= t.mean * (1.0 - 1e-12), "{t:?}");
    assert!(t.wall >= t.busiest, "{t:?}");
    // The fused steps open the upper ranges' first blocks after the pass.
    assert_eq!(t.openings, three.fused_steps(), "{t:?}");
    assert!(t.after > 0.0, "{t:?}");
    let mut one = sim(&lattice_scene(&law, 2000, 1));
    one.step(40).unwrap();
    assert_eq!(one.pass_timing(), PassTiming::default());
}

/// Frictionless: no torque, so no rotation is integrated.
#[test]
fn a_frictionless_bed_in_one_call_equals_single_steps() {
    let law = hertz_mindlin("sand", "sand", 0.5, 0.0);
    one_call_agrees_with_single_steps(&lattice_scene(&law, 600, 1), 400);
}

/// Two grains meeting at 60 m/s without gravity: the overlap guard aborts
/// during the impact.
fn collision() -> Scene {
    let text = simulation(1.0, Some(2.0e-8), Some([0.0; 3]), 1)
        + &material("sand", 1.0e8, 0.3, 2650.0)
        + &hertz_mindlin("sand", "sand", 0.5, 0.5);
    let mut s = scene_from(&text);
    let grain = |x: f64, v: f64| ParticleSpec {
        position: [x, 0.0, 0.0],
        velocity: [v, 0.0, 0.0],
        angular_velocity: [0.0; 3],
        radius: 1e-3,
        material: "sand".into(),
    };
    s.particles = vec![grain(0.0, 30.0), grain(2.1e-3, -30.0)];
    s
}

fn abort_step(r: Result<(), EngineError>) -> u64 {
    match r {
        Err(EngineError::Stability(e)) => {
            assert_eq!(e.quantity, "overlap/radius", "{}", e.message);
            e.step
        }
        other => panic!("expected the overlap abort, got {other:?}"),
    }
}

/// An abort in the middle of a call, on a step whose closing kick was
/// deferred: the call still leaves that step's state, kicked.
#[test]
fn an_abort_inside_a_call_leaves_the_state_of_single_steps() {
    let s = collision();
    let mut whole = sim(&s);
    let at = abort_step(whole.step(100_000));
    // The call fused steps with the next opening, but not the aborting one
    // (the overlap bound stopped it in time).
    assert!(whole.fused_steps() > 0);
    // Not an energy-check step (every 16th), where the kick is not deferred.
    assert!(
        !at.is_multiple_of(16),
        "the abort should fall on a deferring step ({at})"
    );
    let mut single = sim(&s);
    for _ in 1..at {
        single.step(1).unwrap();
    }
    assert_eq!(abort_step(single.step(1)), at);
    assert_eq!(whole.step_count(), single.step_count());
    assert!(
        motion(&whole) == motion(&single),
        "the aborted call's state differs from single steps'"
    );
}
