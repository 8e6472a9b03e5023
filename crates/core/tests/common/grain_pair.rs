//! Two sand grains (r = 5 mm, E = 3e10 Pa) meeting head on at ±50 m/s: the
//! collision of the crushing tests, with its analytic references.

use soilpen_core::contact::hertz_mindlin::hertz_impact;
use soilpen_core::Simulation;

/// Grain radius \[m\].
pub const R: f64 = 0.005;
/// Each grain's speed \[m/s\].
pub const V: f64 = 50.0;
/// Young's modulus \[Pa\].
pub const E: f64 = 3.0e10;
/// Poisson's ratio.
pub const NU: f64 = 0.3;
/// Grain density \[kg/m³\].
pub const RHO: f64 = 2650.0;

/// One grain's mass \[kg\].
pub fn grain_mass() -> f64 {
    RHO * 4.0 / 3.0 * std::f64::consts::PI * R.powi(3)
}

/// Hertz's peak force of the head-on impact \[N\].
pub fn hertz_peak_force() -> f64 {
    let e_star = E / (2.0 * (1.0 - NU * NU));
    let m = grain_mass();
    let (_, f_max, _) = hertz_impact(e_star, 0.5 * R, 0.5 * m, 2.0 * V);
    f_max
}

/// The collision's input (kinetic) energy \[J\].
pub fn input_energy() -> f64 {
    grain_mass() * V * V
}

/// Total linear momentum of `sim`'s particles \[kg·m/s\].
pub fn momentum(sim: &Simulation) -> [f64; 3] {
    sim.velocities()
        .iter()
        .zip(sim.masses())
        .fold([0.0; 3], |a, (v, m)| {
            [a[0] + m * v[0], a[1] + m * v[1], a[2] + m * v[2]]
        })
}
