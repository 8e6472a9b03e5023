//! A scene with a `[bed]`: the bed is generated once into the scene's
//! directory, its grains become particles and its container walls, the
//! report is kept, a second assembly reuses the file, and a projectile
//! starting inside the bed is refused (release: a few seconds).

mod common;
use common::*;
use soilpen_core::bed::{self, BedStatus};
use soilpen_core::scene::Scene;
use soilpen_core::{EngineError, Simulation};
use std::path::PathBuf;

/// Sand and steel with a generated `[bed]` of sand grains.
fn scene_text() -> String {
    simulation(1.0e-4, None, None, 1)
        + &material("sand", 5.0e7, 0.3, 2650.0)
        + &material("steel", 2.0e11, 0.3, 7800.0)
        + &hertz_mindlin("sand", "sand", 0.5, 0.5)
        + &hertz_mindlin("sand", "steel", 0.5, 0.3)
        + r#"[bed]
min = [0.0, 0.0, 0.0]
max = [0.012, 0.012, 0.01]
material = "sand"
target_density = 1350.0
density_tolerance = 0.15
seed = 3

[bed.radii]
distribution = "uniform"
radius_min = 1.0e-3
radius_max = 1.3e-3
"#
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("soilpen-bedscene-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn a_bed_becomes_particles_and_walls_and_is_reused() {
    let dir = scratch("reuse");
    let scene = Scene::from_toml_str(&scene_text(), None).unwrap();
    let Some((
        path,
        BedStatus::NotGenerated {
            estimated_particles,
            ..
        },
    )) = bed::status(&scene, &dir).unwrap()
    else {
        panic!("no bed file yet");
    };
    assert!(
        path.starts_with(dir.join("generated")),
        "{}",
        path.display()
    );
    let name = path.file_name().unwrap().to_string_lossy().to_string();
    assert!(
        name.starts_with("bed-") && name.ends_with(".bed.csv"),
        "{name}"
    );

    let mut sim = Simulation::new(&scene, &dir).expect("bed generated and assembled");
    let report = sim.bed_report().expect("a bed report").clone();
    assert!(path.is_file());
    assert_eq!(sim.particle_count(), report.particles);
    assert!(report.relative_error.abs() <= 0.15, "{report:?}");
    let n = report.particles as f64;
    assert!(
        (estimated_particles as f64 - n).abs() < 0.3 * n,
        "estimate {estimated_particles} for {n} grains"
    );
    // Grains inside the container: the walls hold them (nothing falls out).
    sim.step(50).unwrap();
    assert!(sim.positions().iter().all(|x| x[2] > -1e-4));

    match bed::status(&scene, &dir).unwrap() {
        Some((p, BedStatus::Ready(r))) => {
            assert_eq!(p, path);
            assert_eq!(*r, report);
        }
        other => panic!("expected the bed to be ready: {other:?}"),
    }
    let again = Simulation::new(&scene, &dir).unwrap();
    assert_eq!(again.bed_report(), Some(&report));
    assert_eq!(
        again.positions(),
        Simulation::new(&scene, &dir).unwrap().positions()
    );

    // A projectile inside the bed is refused at assembly.
    let inside = format!(
        "{}\n[projectile]\nkind = \"rigid\"\nmaterial = \"steel\"\nshape = \"sphere\"\ndiameter = 0.006\nposition = [0.006, 0.006, 0.004]\nvelocity = [0.0, 0.0, -10.0]\n",
        scene_text()
    );
    let s = Scene::from_toml_str(&inside, None).unwrap();
    match Simulation::new(&s, &dir) {
        Err(e @ EngineError::Scene(_)) | Err(e @ EngineError::Assembly(_)) => {
            assert!(e.to_string().contains("inside the bed"), "{e}")
        }
        Err(e) => panic!("unexpected error {e}"),
        Ok(_) => panic!("a projectile inside the bed must be refused"),
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
