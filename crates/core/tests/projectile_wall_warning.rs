//! A rigid projectile does not contact walls: a run whose projectile
//! reaches one says so in its warnings, naming the wall, step and time;
//! a projectile that stays clear of the walls gets no such warning.

mod common;

use common::{material, plane_wall, rigid_sphere, simulation};
use soilpen_core::scene::Scene;
use soilpen_core::Simulation;
use std::path::Path;

/// A steel ball (r = 15 mm) falling at `v` onto the plane z = 0 (walls[1];
/// walls[0] is a plane far to the side), starting with its lowest point
/// 5 mm above it, for 1 ms.
fn run(v: f64) -> Vec<String> {
    let text = simulation(1.0e-3, Some(1.0e-6), Some([0.0; 3]), 0)
        + &material("steel", 2.1e11, 0.3, 7850.0)
        + &plane_wall([-1.0, 0.0, 0.0], [1.0, 0.0, 0.0], "steel")
        + &plane_wall([0.0, 0.0, 0.0], [0.0, 0.0, 1.0], "steel")
        + &rigid_sphere("steel", 0.03, [0.0, 0.0, 0.02], [0.0, 0.0, -v]);
    let s = Scene::from_toml_str(&text, None).unwrap();
    let mut sim = Simulation::new(&s, Path::new(".")).unwrap();
    sim.run().unwrap();
    sim.warnings().to_vec()
}

#[test]
fn a_rigid_projectile_reaching_a_wall_is_reported() {
    // 10 m/s × 1 ms = 10 mm of travel: the ball's lowest point passes the
    // plane after 0.5 ms (5 mm), and the guard looks every 16 steps.
    let w = run(10.0);
    let hit: Vec<_> = w
        .iter()
        .filter(|m| m.contains("reached walls[1]"))
        .collect();
    assert_eq!(hit.len(), 1, "{w:?}");
    assert!(hit[0].contains("does not contact walls") && hit[0].contains("step"));
    // The first look after the crossing is step 512 (t = 5.12e-4 s), 0.12 mm in.
    assert!(
        hit[0].contains("at step 512 ") && hit[0].contains("1.200e-4 m"),
        "{}",
        hit[0]
    );
    // 4 m/s: 4 mm of travel, the ball stops 1 mm short of the plane.
    assert!(run(4.0).iter().all(|m| !m.contains("reached walls")));
}
