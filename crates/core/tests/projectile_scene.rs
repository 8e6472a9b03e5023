//! `[projectile]` in a scene: errors with key, line and column (a projectile
//! starting inside the bed, a missing law, an unknown material, a bad value),
//! the same refusal for particles from a file, and nothing built without one.

mod common;
use common::*;
use soilpen_core::scene::{Scene, SceneError};
use soilpen_core::{EngineError, Simulation};
use std::path::Path;

/// One sand grain and a steel sphere above it, with both laws.
fn good() -> String {
    r#"[simulation]
duration = 1.0e-3

"#
    .to_string()
        + &material("sand", 1.0e8, 0.3, 2650.0)
        + &material("steel", 2.0e11, 0.3, 7850.0)
        + &hertz_mindlin_default_friction("sand", "sand", 0.5)
        + &hertz_mindlin_default_friction("sand", "steel", 0.5)
        + r#"[[particles]]
position = [0.0, 0.0, 0.0]
radius = 0.001
material = "sand"

[projectile]
kind = "rigid"
material = "steel"
shape = "sphere"
diameter = 0.03
position = [0.0, 0.0, 0.02]
velocity = [0.0, 0.0, -10.0]
"#
}

fn err(text: &str) -> SceneError {
    Scene::from_toml_str(text, Some(Path::new("scene.toml"))).expect_err("scene should be refused")
}

fn line_of(text: &str, needle: &str) -> usize {
    text.lines().position(|l| l.starts_with(needle)).unwrap() + 1
}

#[test]
fn a_good_projectile_scene_loads_and_runs() {
    let s = Scene::from_toml_str(&good(), None).unwrap();
    let mut sim = Simulation::new(&s, Path::new(".")).unwrap();
    assert_eq!(sim.projectile_position(), Some([0.0, 0.0, 0.02]));
    assert_eq!(sim.projectile_velocity(), Some([0.0, 0.0, -10.0]));
    assert_eq!(sim.projectile_angular_velocity(), Some([0.0; 3]));
    let q = sim.projectile_orientation().unwrap();
    assert!((q.iter().map(|c| c * c).sum::<f64>() - 1.0).abs() < 1e-15);
    sim.step(10).unwrap();
    assert_eq!(sim.projectile_trajectory()[0].time, 0.0);
    assert!(sim.projectile_force().is_some());
    assert!(sim.set_trajectory_interval(-1.0).is_err());
    assert!(sim.set_trajectory_interval(f64::NAN).is_err());
}

#[test]
fn without_a_projectile_nothing_is_built() {
    let good = good();
    let text = &good[..good.find("[projectile]").unwrap()];
    let s = Scene::from_toml_str(text, None).unwrap();
    let mut sim = Simulation::new(&s, Path::new(".")).unwrap();
    sim.step(5).unwrap();
    assert!(sim.projectile_position().is_none() && sim.projectile_velocity().is_none());
    assert!(sim.projectile_angular_velocity().is_none() && sim.projectile_force().is_none());
    assert!(sim.projectile_orientation().is_none() && sim.projectile_state().is_none());
    assert!(sim.projectile_trajectory().is_empty());
    let plane = soilpen_core::projectile::SurfacePlane {
        point: [0.0; 3].into(),
        normal: [0.0, 0.0, 1.0].into(),
    };
    assert!(sim.penetration_measures(&plane).is_none());
    assert_eq!(sim.energy().projectile_kinetic, 0.0);
    assert!(!sim.dt_reason().contains("projectile"));
}

#[test]
fn a_projectile_starting_inside_the_bed_is_refused_with_its_line() {
    let text = good().replace(
        "position = [0.0, 0.0, 0.02]",
        "position = [0.0, 0.0, 0.0155]",
    );
    let e = err(&text);
    assert_eq!(e.key(), "projectile.position");
    let msg = e.to_string();
    assert!(
        msg.contains("inside the bed") && msg.contains("particles[0]"),
        "{msg}"
    );
    let l = e.location().unwrap();
    assert_eq!(
        l.line,
        Some(line_of(&text, "position = [0.0, 0.0, 0.0155]"))
    );
    assert!(l.column.is_some());
}

#[test]
fn particles_from_a_file_are_checked_at_assembly() {
    let dir = std::env::temp_dir().join(format!("soilpen_projectile_scene_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(
        dir.join("grains.csv"),
        "x,y,z,radius\n0.0,0.0,0.005,0.001\n",
    )
    .unwrap();
    let text = format!(
        "{}\n[[particle_files]]\npath = \"grains.csv\"\nmaterial = \"sand\"\n",
        good().replace(
            "position = [0.0, 0.0, 0.02]",
            "position = [0.0, 0.0, 0.0205]"
        )
    );
    let s = Scene::from_toml_str(&text, None).unwrap();
    let e = Simulation::new(&s, &dir).err().expect("refused");
    let _ = std::fs::remove_dir_all(&dir);
    match e {
        EngineError::Scene(se) => {
            assert_eq!(se.key(), "projectile.position");
            assert!(se.to_string().contains("particle 1"), "{se}");
        }
        other => panic!("{other}"),
    }
}

#[test]
fn a_missing_projectile_law_names_the_pair() {
    let text = good().replace(
        "[[interactions]]\nmaterials = [\"sand\", \"steel\"]\nmodel = \"hertz-mindlin\"\nrestitution = 0.5\n",
        "",
    );
    let e = err(&text);
    assert_eq!(e.key(), "projectile.material");
    assert!(e.to_string().contains("\"sand\", \"steel\""), "{e}");
    assert!(e.location().unwrap().line.is_some());
}

#[test]
fn unknown_material_and_bad_values_name_their_keys() {
    let e = err(&good().replace("material = \"steel\"", "material = \"lead\""));
    assert_eq!(e.key(), "projectile.material");
    let text = good().replace("diameter = 0.03", "diameter = -0.03");
    let e = err(&text);
    assert_eq!(e.key(), "projectile.diameter");
    assert_eq!(
        e.location().unwrap().line,
        Some(line_of(&text, "diameter = -0.03"))
    );
    // A deformable projectile needs a mesh or an element size.
    let e = err(&good().replace("kind = \"rigid\"", "kind = \"deformable\""));
    assert_eq!(e.key(), "projectile.element_size");
    let e = err(&good().replace("shape = \"sphere\"", "shape = \"cube\""));
    assert!(e.key().starts_with("projectile"), "{}", e.key());
}
