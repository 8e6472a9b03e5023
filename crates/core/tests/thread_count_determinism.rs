//! The same scene on 1, 2 and 3 threads gives bit-identical state after many
//! steps (friction, rolling spring, damping, walls, re-sorting and rebuilds).

mod common;
use common::*;

/// Sand with spring–dashpot rolling in an open steel box (no projectile).
fn scene_text() -> String {
    simulation(1.0, Some(2.0e-6), None, 1) + &rolling_sand_in_steel_box(None)
}

#[allow(clippy::type_complexity)]
fn run(
    threads: usize,
    one_class: bool,
) -> (Vec<[f64; 3]>, Vec<[f64; 3]>, Vec<[f64; 3]>, u64, [f64; 4]) {
    let text = scene_text();
    // One class (sand walls, no sand–steel pair): the fused compute/gather path.
    let text = if one_class {
        let cut = text.find("[[interactions]]\nmaterials = [\"sand\", \"steel\"]");
        let tail = text.find("[[walls]]");
        let (cut, tail) = (cut.expect("pair"), tail.expect("walls"));
        format!("{}{}", &text[..cut], &text[tail..])
            .replace("material = \"steel\"", "material = \"sand\"")
    } else {
        text.to_string()
    };
    let mut s = scene_from(&text);
    s.simulation.threads = threads;
    fill_lattice(
        &mut s,
        "sand",
        1e-3,
        2.1e-3,
        [0.0; 3],
        [0.03, 0.03, 0.05],
        1e-4,
        0.5,
        3000,
        11,
    );
    let mut sim = sim(&s);
    assert_eq!(sim.threads(), threads);
    assert_eq!(sim.law_classes().len(), if one_class { 1 } else { 2 });
    sim.step(1500).unwrap();
    let e = sim.energy();
    (
        sim.positions(),
        sim.velocities(),
        sim.angular_velocities(),
        sim.rebuild_count(),
        [e.kinetic, e.elastic, e.friction, e.rolling],
    )
}

fn bits(v: &[[f64; 3]]) -> Vec<[u64; 3]> {
    v.iter().map(|x| x.map(f64::to_bits)).collect()
}

#[test]
fn one_two_and_three_threads_agree_bit_for_bit() {
    agree(false);
}

/// A single law class takes the fused compute/gather path, whose block
/// ranges follow the thread count: the result must not.
#[test]
fn one_class_fused_path_agrees_bit_for_bit() {
    agree(true);
}

fn agree(one_class: bool) {
    let one = run(1, one_class);
    assert!(one.3 > 1, "the run should rebuild (and re-sort) its lists");
    for t in [2, 3] {
        let other = run(t, one_class);
        assert!(
            bits(&one.0) == bits(&other.0),
            "positions differ on {t} threads"
        );
        assert!(
            bits(&one.1) == bits(&other.1),
            "velocities differ on {t} threads"
        );
        assert!(
            bits(&one.2) == bits(&other.2),
            "angular velocities differ on {t} threads"
        );
        assert_eq!(one.3, other.3);
        assert_eq!(
            one.4.map(f64::to_bits),
            other.4.map(f64::to_bits),
            "energies"
        );
    }
}
