//! A ricochet's summary: a steel ball dropped at 10 m/s straight onto a
//! column of a touching cubic lattice of 147 stiff, elastic, frictionless
//! grains (no gravity) bounces back out. Its final depth along the line of
//! flight is then negative (it came back out), so the reference error is
//! taken on the largest depth reached, and a warning says so.

mod common;
use common::*;
use soilpen_core::output::{run, RunEnd, RunPlan};
use soilpen_core::Simulation;
use std::ops::ControlFlow;

/// Stiff, elastic, frictionless grains in an open steel box, a steel ball
/// above them, no gravity.
fn scene_text() -> String {
    simulation(1.5e-3, Some(2.0e-7), Some([0.0; 3]), 1)
        + &material("grain", 2.0e11, 0.3, 2650.0)
        + &material("steel", 2.0e11, 0.3, 7800.0)
        + &hertz_mindlin("grain", "grain", 1.0, 0.0)
        + &hertz_mindlin("grain", "steel", 1.0, 0.0)
        + &open_box([0.03, 0.03, 0.05], "steel")
        + &rigid_sphere("steel", 0.01, [0.014, 0.014, 0.02], [0.0, 0.0, -10.0])
        + &surface([0.0, 0.0, 0.012], [0.0, 0.0, 1.0])
        + r#"[output]
history_interval = 1.0e-4

[reference]
horizontal_m = 0.002
normal_m = 0.002
source = "made up for the test"
"#
}

#[test]
fn a_ricochet_compares_the_largest_depth_with_the_reference_and_says_so() {
    let mut s = scene_from(&scene_text());
    fill_lattice(
        &mut s,
        "grain",
        2e-3,
        4.0e-3,
        [0.0, 0.0, 0.0],
        [0.03, 0.03, 0.0126],
        0.0,
        0.0,
        1000,
        7,
    );
    let out = std::env::temp_dir().join(format!("soilpen-ricochet-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let mut sim = Simulation::new(&s, &case("")).unwrap();
    let plan = RunPlan::new(&s, &sim, Some(out.clone()));
    let rec = run(&mut sim, &plan, |_| ControlFlow::Continue(())).unwrap();
    assert_eq!(rec.end, RunEnd::Completed);
    let text = std::fs::read_to_string(out.join("summary.json")).unwrap();
    let js: serde_json::Value = serde_json::from_str(&text).unwrap();
    let p = &js["penetration"];
    println!(
        "penetration {p}\nerror {}\nwarnings {}",
        js["error"], js["warnings"]
    );
    assert_eq!(p["outcome"], "ricochet", "{p}");
    assert_eq!(js["skidding"], true);
    let (h, h_max) = (
        p["horizontal_m"].as_f64().unwrap(),
        p["max_horizontal_m"].as_f64().unwrap(),
    );
    let (z, z_max) = (
        p["normal_m"].as_f64().unwrap(),
        p["max_normal_m"].as_f64().unwrap(),
    );
    // Back out: the front is above the entry point again, and no longer
    // below the surface; it had been in (the grains gave way under it).
    assert!(h < 0.0 && z == 0.0, "{p}");
    assert!(h_max > 0.0 && z_max > 0.0, "{p}");
    // The errors are those of the largest depths, not of the final ones.
    let e = &js["error"];
    assert_eq!(e["basis"], "largest depth (ricochet)");
    let rel = |x: f64| (x - 0.002) / 0.002;
    assert!(
        (e["horizontal_m"].as_f64().unwrap() - rel(h_max)).abs() < 1e-12,
        "{e}"
    );
    assert!(
        (e["normal_m"].as_f64().unwrap() - rel(z_max)).abs() < 1e-12,
        "{e}"
    );
    let warned = js["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|w| w.as_str())
        .any(|w| w.contains("ricocheted") && w.contains("largest depths"));
    assert!(warned, "{}", js["warnings"]);
    std::fs::remove_dir_all(&out).unwrap();
}
