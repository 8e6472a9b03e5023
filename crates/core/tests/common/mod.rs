//! Helpers shared by the verification tests: scene loading, repeated scene
//! TOML fragments and impact histories.
#![allow(dead_code)]

pub mod grain_pair;
mod scene_text;
// Not every test target builds its scene from these fragments.
#[allow(unused_imports)]
pub use scene_text::*;

use soilpen_core::scene::Scene;
use soilpen_core::Simulation;
use std::path::{Path, PathBuf};

/// `cases/verification/<name>`.
pub fn case(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../cases/verification")
        .join(name)
}

/// Loads a verification scene.
pub fn scene(name: &str) -> Scene {
    Scene::from_toml_file(&case(name)).expect("verification scene loads")
}

/// A simulation of `scene` with its file's directory as base.
pub fn sim(scene: &Scene) -> Simulation {
    Simulation::new(scene, &case("")).expect("simulation assembles")
}

/// What one normal impact did.
#[derive(Debug, Clone, Copy)]
pub struct Impact {
    pub max_overlap: f64,
    pub max_force: f64,
    pub duration: f64,
    pub speed_in: f64,
    pub speed_out: f64,
}

/// Steps until the contact has ended, tracking `overlap(positions)` and the
/// force on particle 0 from its velocity change (`m Δv / dt`, the mean of the
/// forces at the two ends of the step).
pub fn impact(sim: &mut Simulation, overlap: impl Fn(&[[f64; 3]]) -> f64, axis: usize) -> Impact {
    let m = sim.masses()[0];
    let dt = sim.dt();
    let speed_in = sim.velocities()[0][axis].abs();
    let mut prev_d = overlap(&sim.positions());
    let mut prev_v = sim.velocities()[0][axis];
    let (mut t_start, mut t_end) = (None, None);
    let (mut max_d, mut max_f) = (0.0f64, 0.0f64);
    for _ in 0..10_000_000u64 {
        sim.step(1).expect("step");
        let d = overlap(&sim.positions());
        let v = sim.velocities()[0][axis];
        let t = sim.time();
        max_d = max_d.max(d);
        max_f = max_f.max((m * (v - prev_v) / dt).abs());
        if prev_d <= 0.0 && d > 0.0 {
            t_start = Some(t - dt * d / (d - prev_d));
        }
        if prev_d > 0.0 && d <= 0.0 {
            t_end = Some(t - dt * d / (d - prev_d));
            break;
        }
        prev_d = d;
        prev_v = v;
    }
    let (a, b) = (
        t_start.expect("contact began"),
        t_end.expect("contact ended"),
    );
    // One more step so the last force has been applied in full.
    sim.step(1).expect("step");
    Impact {
        max_overlap: max_d,
        max_force: max_f,
        duration: b - a,
        speed_in,
        speed_out: sim.velocities()[0][axis].abs(),
    }
}

/// `∫₀¹ (1 − x^{5/2})^{-1/2} dx` (Hertz contact-time integral), by Simpson
/// after `x = 1 − u²`.
pub fn hertz_time_integral() -> f64 {
    let n = 200_000;
    let h = 1.0 / n as f64;
    let f = |u: f64| {
        if u == 0.0 {
            2.0 / 2.5f64.sqrt()
        } else {
            2.0 * u / (1.0 - (1.0 - u * u).powf(2.5)).sqrt()
        }
    };
    let mut s = f(0.0) + f(1.0);
    for k in 1..n {
        s += f(k as f64 * h) * if k % 2 == 1 { 4.0 } else { 2.0 };
    }
    s * h / 3.0
}

/// Exact Hertz impact: `(δ_max, F_max, t_c)`, with `t_c = 2 δ_max/v · I`.
pub fn hertz_exact(e_star: f64, r_star: f64, m_star: f64, v: f64) -> (f64, f64, f64) {
    let d = (15.0 * m_star * v * v / (16.0 * e_star * r_star.sqrt())).powf(0.4);
    let f = 4.0 / 3.0 * e_star * r_star.sqrt() * d.powf(1.5);
    (d, f, 2.0 * d / v * hertz_time_integral())
}

/// `E*` of two materials (E, ν).
pub fn e_star(a: (f64, f64), b: (f64, f64)) -> f64 {
    1.0 / ((1.0 - a.1 * a.1) / a.0 + (1.0 - b.1 * b.1) / b.0)
}

/// Relative error.
pub fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// A scene from TOML text (no particles needed in the text).
pub fn scene_from(text: &str) -> Scene {
    Scene::from_toml_str(text, None).expect("test scene parses")
}

/// Deterministic pseudo-random numbers in [0, 1) (64-bit LCG, top bits).
pub struct Lcg(pub u64);
impl Lcg {
    pub fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn sym(&mut self) -> f64 {
        2.0 * self.next() - 1.0
    }
}

/// Up to `grains` sand grains of 1 mm on a jittered lattice (spacing 2.1 mm,
/// jitter 0.1 mm, speeds up to 0.5 m/s, seed 11) filling the 3 cm box of
/// `rolling_sand_in_steel_box`: the jostled bed of the determinism,
/// checkpoint and crushing tests.
#[allow(dead_code)]
pub fn fill_jostled_box(s: &mut Scene, grains: usize) {
    fill_lattice(
        s,
        "sand",
        1e-3,
        2.1e-3,
        [0.0; 3],
        [0.03, 0.03, 0.03],
        1e-4,
        0.5,
        grains,
        11,
    );
}

/// Adds particles of radius `r` on a cubic lattice of spacing `a` filling
/// `[lo, hi]`, jittered by `jitter`, with random velocities of size ≤ `v`.
#[allow(clippy::too_many_arguments)]
pub fn fill_lattice(
    s: &mut Scene,
    material: &str,
    r: f64,
    a: f64,
    lo: [f64; 3],
    hi: [f64; 3],
    jitter: f64,
    v: f64,
    max: usize,
    seed: u64,
) {
    let mut rng = Lcg(seed);
    let n = [0, 1, 2].map(|k| ((hi[k] - lo[k] - 2.0 * r) / a).floor() as usize + 1);
    for iz in 0..n[2] {
        for iy in 0..n[1] {
            for ix in 0..n[0] {
                if s.particles.len() >= max {
                    return;
                }
                let p = [ix, iy, iz].map(|i| i as f64 * a);
                s.particles.push(soilpen_core::scene::ParticleSpec {
                    position: [
                        lo[0] + r + p[0] + jitter * rng.sym(),
                        lo[1] + r + p[1] + jitter * rng.sym(),
                        lo[2] + r + p[2] + jitter * rng.sym(),
                    ],
                    velocity: [v * rng.sym(), v * rng.sym(), v * rng.sym()],
                    angular_velocity: [0.0; 3],
                    radius: r,
                    material: material.to_string(),
                });
            }
        }
    }
}
