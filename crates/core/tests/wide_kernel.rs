//! The AVX-512 contact kernel (Hertz–Mindlin + Coulomb friction, no rolling
//! resistance; `contact/kernel_avx512.rs`) against the scalar kernel, its
//! independent reference: a dense jostled bed with friction, walls and
//! rebuilds, run once on each path, must end in bit-identical states and
//! energy books. The wide path is chosen at run time; where the processor
//! lacks AVX-512 both runs take the scalar path and the test says so.
//!
//! One test in this file: the path switch is process-wide.

mod common;
use common::*;
use soilpen_core::contact::{set_wide_kernel, wide_kernel_active};

/// Frictional sand (μ 0.5, restitution 0.5, no rolling) in an open sand box:
/// one law class with one pair, the wide kernel's class.
fn scene_text(threads: usize) -> String {
    simulation(1.0, Some(2.0e-6), None, threads)
        + &material("sand", 1.0e8, 0.3, 2650.0)
        + &hertz_mindlin("sand", "sand", 0.5, 0.5)
        + &open_box([0.03, 0.03, 0.1], "sand")
}

/// Positions, velocities, angular velocities (as bits), rebuilds and the
/// energy books (kinetic, elastic, friction, damping) after the run, and
/// the largest overlap ratio (bits) and its particle after every 10 steps.
type State = (
    Vec<[u64; 3]>,
    Vec<[u64; 3]>,
    Vec<[u64; 3]>,
    u64,
    [u64; 4],
    Vec<(u64, usize)>,
);

fn run(wide: bool, grains: usize, threads: usize) -> State {
    set_wide_kernel(wide);
    let mut s = scene_from(&scene_text(threads));
    // 1 mm grains 1.99 mm apart: every neighbour pair overlaps by 0.5 % of
    // the radius at the start, less the jitter (0.1 mm), so most candidates
    // touch and the fast ones (0.5 m/s) slide.
    fill_lattice(
        &mut s,
        "sand",
        1e-3,
        1.99e-3,
        [0.0; 3],
        [0.03, 0.03, 0.03],
        1e-4,
        0.5,
        grains,
        7,
    );
    let mut sim = sim(&s);
    // Steps in runs of 10: the last step of each sums the elastic energy
    // (the kernel's `ENERGY` variant), the others do not.
    let mut peaks = Vec::new();
    for _ in 0..60 {
        sim.step(10).unwrap();
        peaks.push((
            sim.max_overlap_ratio().to_bits(),
            sim.max_overlap_particle(),
        ));
    }
    let e = sim.energy();
    let bits = |v: Vec<[f64; 3]>| v.iter().map(|x| x.map(f64::to_bits)).collect();
    (
        bits(sim.positions()),
        bits(sim.velocities()),
        bits(sim.angular_velocities()),
        sim.rebuild_count(),
        [e.kinetic, e.elastic, e.friction, e.damping].map(f64::to_bits),
        peaks,
    )
}

#[test]
fn wide_kernel_matches_the_scalar_kernel_bit_for_bit() {
    let scalar = run(false, 2000, 1);
    assert!(!wide_kernel_active());
    let wide = run(true, 2000, 1);
    let has = cfg!(target_arch = "x86_64") && {
        #[cfg(target_arch = "x86_64")]
        let h = is_x86_feature_detected!("avx512f")
            && is_x86_feature_detected!("avx512dq")
            && is_x86_feature_detected!("avx2");
        #[cfg(not(target_arch = "x86_64"))]
        let h = false;
        h
    };
    assert_eq!(wide_kernel_active(), has);
    if !has {
        eprintln!("no AVX-512 here: both runs took the scalar kernel");
    }
    // The bed must have exercised the kernel's branches: contacts that
    // slide (friction work) and stick (tangential damping), lists rebuilt.
    let friction = f64::from_bits(scalar.4[2]);
    assert!(friction > 0.0, "no sliding: friction book {friction}");
    assert!(scalar.3 > 1, "the run should rebuild its lists");
    assert!(scalar.0 == wide.0, "positions differ");
    assert!(scalar.1 == wide.1, "velocities differ");
    assert!(scalar.2 == wide.2, "angular velocities differ");
    assert_eq!(scalar.3, wide.3, "rebuilds");
    assert_eq!(scalar.4, wide.4, "energy books");
    // Small beds (a last block of a few particles, where the owners'
    // window falls back to gathers, and chunk tails under eight slots) and
    // two threads: the wide path on 2 threads against the scalar one on 1.
    for (grains, threads) in [(1, 1), (9, 2), (263, 2), (700, 2)] {
        let scalar = run(false, grains, 1);
        let wide = run(true, grains, threads);
        assert!(
            scalar == wide,
            "{grains} grains on {threads} threads differ"
        );
    }
}
