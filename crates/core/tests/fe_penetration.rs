//! Penetration measures of a deformable projectile: the same trajectory
//! record and measures as a rigid one, with the mesh's own extent. A steel
//! sphere in free flight through a "surface" plane (no particles, no walls,
//! no gravity) has a kinematic answer: the foremost point travels
//! `v t − gap` beyond the plane, and nothing deforms the body, so no FE
//! guard speaks.

mod common;
use common::*;
use soilpen_core::scene::Scene;
use soilpen_core::Simulation;
use std::path::Path;

/// A steel sphere (30 mm, E 210 GPa) of `kind` in free flight at 20 m/s
/// towards the surface plane z = 0, its front 35 mm above it.
fn scene(kind: &str) -> String {
    r#"[simulation]
duration = 0.005
dt = 2.0e-7               # under the 5 mm elements' Courant step (~3e-7 s)
gravity = [0.0, 0.0, 0.0]

"#
    .to_string()
        + &material("steel", 2.1e11, 0.3, 7850.0)
        + &format!(
            r#"[projectile]
kind = "{kind}"
material = "steel"
shape = "sphere"
diameter = 0.03
element_size = 0.005
position = [0.0, 0.0, 0.05]
velocity = [0.0, 0.0, -20.0]

"#
        )
        + &surface([0.0; 3], [0.0, 0.0, 1.0])
}

fn measures(kind: &str) -> (f64, f64, f64, usize, Vec<String>) {
    let text = scene(kind);
    let text = if kind == "rigid" {
        text.replace("element_size = 0.005\n", "")
    } else {
        text
    };
    let s = Scene::from_toml_str(&text, None).unwrap();
    let mut sim = Simulation::new(&s, Path::new(".")).unwrap();
    sim.run().unwrap();
    let surface = soilpen_core::projectile::measures::SurfacePlane {
        point: [0.0, 0.0, 0.0].into(),
        normal: [0.0, 0.0, 1.0].into(),
    };
    let m = sim.penetration_measures(&surface).expect("measured");
    (
        m.depth_along_line,
        m.normal_depth,
        m.max_normal_depth,
        sim.projectile_trajectory().len(),
        sim.warnings().to_vec(),
    )
}

#[test]
fn a_deformable_sphere_is_measured_like_a_rigid_one() {
    // Travel 20 m/s × 0.005 s = 0.1 m; the lowest point starts 0.035 m above
    // the plane, so it ends 0.065 m beyond it, along the line and below the
    // surface alike.
    let want = 0.1 - (0.05 - 0.015);
    let (h_r, n_r, max_r, samples_r, _) = measures("rigid");
    let (h_d, n_d, max_d, samples_d, warnings) = measures("deformable");
    // Free flight deforms nothing: no hourglass-share warning from the
    // rounding-size internal energy (it warned at 29 % before the floor).
    assert!(warnings.is_empty(), "{warnings:?}");
    // Rigid: the exact sphere (to rounding of the time sum).
    assert!(
        (h_r - want).abs() < 1e-9 && (n_r - want).abs() < 1e-9,
        "{h_r} {n_r}"
    );
    // Deformable: the foremost node of the O-grid mesh lies on the sphere
    // (the pole), and nothing deforms it in free flight: the same to 1e-6 m
    // (the mesh's centre of mass is the lumped nodes', within 1e-6 of the
    // ball's centre).
    assert!((h_d - want).abs() < 1e-6, "{h_d} vs {want}");
    assert!(
        (n_d - want).abs() < 1e-6 && (max_d - max_r).abs() < 1e-6,
        "{n_d} {max_d}"
    );
    // Both keep the default record, one sample per duration / 2000 and t = 0.
    assert_eq!(samples_d, samples_r);
    assert!(samples_d > 2000, "{samples_d}");
}
