//! Tangential and rolling springs persist across neighbour-list rebuilds
//! (and the re-sort that comes with them): an oblique collision of two soft
//! grains comes out the same whether the lists are rebuilt every few steps
//! during the contact or hardly at all.
//!
//! Reference: the same collision without the third grain, a far-away
//! runner whose speed alone forces the rebuilds (it moves half the skin in
//! four steps) and which touches nothing. A spring lost at a rebuild would
//! restart from zero, a spring rotated wrongly would push the wrong way:
//! either changes the spins and the tangential velocities by tens of per
//! cent (the collision mostly sticks).

mod common;
use common::*;

const R: f64 = 0.002;

/// The two grains' velocities and spins after the collision, and the
/// rebuilds during it, with or without the runner.
fn collide(model: &str, runner: bool) -> (Vec<[f64; 3]>, Vec<[f64; 3]>, u64) {
    let sliding = match model {
        "hertz-mindlin" => hertz_mindlin("soft", "soft", 0.8, 0.3),
        _ => {
            linear("soft", "soft", 0.8, 2.0e4, 1.5e4)
                .trim_end()
                .to_string()
                + "\nfriction = 0.3\n\n"
        }
    };
    let law = with_rolling(&sliding, 0.1, Some("spring-dashpot"));
    let mut text = simulation(1.0, Some(1e-6), Some([0.0; 3]), 1)
        + &material("soft", 1.0e8, 0.3, 2650.0)
        + &law
        + &particle([-R - 1e-6, 0.0, 0.0], [0.5, 0.05, 0.02], R, "soft")
        + &particle([R + 1e-6, 0.0, 0.0], [-0.5, -0.05, 0.0], R, "soft");
    if runner {
        text += &particle([0.0, 0.05, 0.0], [0.0, 50.0, 0.0], R, "soft");
    }
    let mut sim = sim(&scene_from(&text));
    let before = sim.rebuild_count();
    let mut touched = false;
    for _ in 0..100_000 {
        sim.step(1).unwrap();
        let x = sim.positions();
        let gap = (0..3)
            .map(|k| (x[1][k] - x[0][k]).powi(2))
            .sum::<f64>()
            .sqrt()
            - 2.0 * R;
        touched |= gap < 0.0;
        if touched && gap > 0.0 {
            break;
        }
    }
    assert!(touched && sim.contact_count() == 0, "the collision ended");
    let (v, w) = (sim.velocities(), sim.angular_velocities());
    (
        v[..2].to_vec(),
        w[..2].to_vec(),
        sim.rebuild_count() - before,
    )
}

#[test]
fn springs_survive_rebuilds_during_a_contact() {
    for model in ["hertz-mindlin", "linear"] {
        let (v0, w0, quiet) = collide(model, false);
        let (v1, w1, busy) = collide(model, true);
        println!(
            "{model}: rebuilds {quiet} without the runner, {busy} with it; spin {:?} / {:?}",
            w0[0], w1[0]
        );
        assert!(
            busy >= 20 && quiet <= 5,
            "{model}: rebuilds {quiet} / {busy}"
        );
        // The collision did load the springs: the grains spin.
        assert!(w0[0][2].abs() > 0.5, "{model}: spin {:?}", w0[0]);
        // Speeds are ~0.5 m/s and R·ω ~0.02 m/s: 1e-9 m/s is rounding.
        for i in 0..2 {
            for k in 0..3 {
                assert!(
                    (v0[i][k] - v1[i][k]).abs() < 1e-9,
                    "{model}: v[{i}][{k}] {} / {}",
                    v0[i][k],
                    v1[i][k]
                );
                assert!(
                    (w0[i][k] - w1[i][k]).abs() * R < 1e-9,
                    "{model}: w[{i}][{k}] {} / {}",
                    w0[i][k],
                    w1[i][k]
                );
            }
        }
    }
}
