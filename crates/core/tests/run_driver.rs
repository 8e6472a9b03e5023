//! The run driver: history rows at the chosen times, snapshots and their
//! `.pvd`, every pinned summary key, the same digest on 1 and 2 threads, a
//! reference compared, and an aborted run that still leaves its outputs.

mod common;
use common::*;
use soilpen_core::output::{run, RunEnd, RunError, RunPlan};
use soilpen_core::scene::Scene;
use soilpen_core::Simulation;
use std::ops::ControlFlow;
use std::path::PathBuf;

/// Sand grains in an open steel box, a steel sphere above them.
fn scene_text() -> String {
    simulation(1.0e-3, Some(2.0e-7), None, 1)
        + &material("sand", 5.0e8, 0.3, 2650.0)
        + &material("steel", 2.0e11, 0.3, 7800.0)
        + &hertz_mindlin("sand", "sand", 0.5, 0.5)
        + &hertz_mindlin("sand", "steel", 0.5, 0.3)
        + &open_box([0.03, 0.03, 0.05], "steel")
        + &rigid_sphere("steel", 0.01, [0.015, 0.015, 0.02], [0.0, 0.0, -10.0])
        + &surface([0.0, 0.0, 0.0126], [0.0, 0.0, 1.0])
        + r#"[output]
history_interval = 1.0e-4
snapshot_interval = 2.5e-4

[reference]
horizontal_m = 0.01
vertical_m = 0.0
skidding = false
source = "made up for the test"
"#
}

/// About 150 grains of 2 mm in a 30 mm box, a 10 mm steel sphere above them.
fn scene(threads: usize) -> Scene {
    let mut s = scene_from(&scene_text());
    s.simulation.threads = threads;
    fill_lattice(
        &mut s,
        "sand",
        2e-3,
        4.2e-3,
        [0.0, 0.0, 0.0],
        [0.03, 0.03, 0.0126],
        1e-4,
        0.0,
        1000,
        7,
    );
    s
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("soilpen-driver-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn drive(s: &Scene, out: Option<PathBuf>) -> (Simulation, soilpen_core::output::RunRecord) {
    let mut sim = Simulation::new(s, &case("")).expect("assembles");
    let plan = RunPlan::new(s, &sim, out);
    let mut calls = 0;
    let rec = run(&mut sim, &plan, |_| {
        calls += 1;
        ControlFlow::Continue(())
    })
    .expect("runs");
    assert!(calls >= 1);
    (sim, rec)
}

#[test]
fn history_snapshots_and_summary_of_a_projectile_run() {
    let s = scene(1);
    assert!(s.particles.len() > 100);
    let out = scratch("full");
    let (sim, rec) = drive(&s, Some(out.clone()));
    assert_eq!(rec.end, RunEnd::Completed);
    let dt = sim.dt();
    // Rows at t = 0 and at the first step at or after each k·1e-4 s.
    let t = rec.history.times();
    assert_eq!(t.len(), 11, "{t:?}");
    for (k, &tk) in t.iter().enumerate() {
        let due = k as f64 * 1e-4;
        assert!(
            tk >= due - 1e-12 && tk < due + dt,
            "row {k}: {tk} for {due}"
        );
    }
    assert!((t[10] - sim.time()).abs() < 1e-15);
    let z = rec.history.column("projectile_z").unwrap();
    assert_eq!(z[0], 0.02);
    assert!(z[10] < 0.02);
    assert!(rec.history.column("projectile_fz").is_some());
    // history.csv holds the same table.
    let csv = soilpen_core::output::History::read(&out.join("history.csv")).unwrap();
    assert_eq!(csv, rec.history);
    // 5 snapshots (0, 0.25, 0.5, 0.75, 1 ms), particles and projectile each.
    assert_eq!(rec.snapshots, 5);
    let pvd = std::fs::read_to_string(out.join("snapshots.pvd")).unwrap();
    assert_eq!(pvd.matches("<DataSet").count(), 10);
    for k in 0..5 {
        let p = out.join(format!("snapshots/particles_{k:06}.vtp"));
        let q = out.join(format!("snapshots/projectile_{k:06}.vtp"));
        assert!(p.is_file() && q.is_file(), "{k}");
        assert!(pvd.contains(&format!("file=\"snapshots/particles_{k:06}.vtp\"")));
    }
    let times: Vec<f64> = pvd
        .lines()
        .filter_map(|l| l.split("timestep=\"").nth(1))
        .map(|l| l.split('"').next().unwrap().parse().unwrap())
        .collect();
    for (i, tt) in times.iter().enumerate() {
        let due = (i / 2) as f64 * 2.5e-4;
        assert!(*tt >= due - 1e-12 && *tt < due + dt, "{times:?}");
    }
    // Summary on disk = summary returned; every pinned key present.
    let text = std::fs::read_to_string(out.join("summary.json")).unwrap();
    let js: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(js, rec.summary);
    for path in [
        "/penetration/horizontal_m",
        "/penetration/vertical_m",
        "/penetration/normal_m",
        "/skidding",
        "/projectile/final_velocity",
        "/run/wall_time_s",
        "/run/steps",
        "/run/particles",
        "/run/particle_steps_per_s",
        "/run/threads",
        "/run/state_digest",
        "/energy/balance_error",
        "/warnings",
        "/reference/horizontal_m",
        "/error/horizontal_m",
    ] {
        assert!(js.pointer(path).is_some(), "missing {path} in {text}");
    }
    let h = js["penetration"]["horizontal_m"].as_f64().unwrap();
    assert!(h > 0.0, "{text}");
    let err = js["error"]["horizontal_m"].as_f64().unwrap();
    assert!((err - (h - 0.01) / 0.01).abs() < 1e-12);
    assert!(
        js["error"]["vertical_m"].is_null(),
        "measured 0: no relative error"
    );
    assert_eq!(js["skidding"], false);
    assert_eq!(js["run"]["steps"], sim.step_count());
    assert_eq!(js["run"]["particles"], s.particles.len());
    assert_eq!(js["run"]["state_digest"].as_str().unwrap().len(), 64);
    assert_eq!(
        js["projectile"]["final_velocity"].as_array().unwrap().len(),
        3
    );
    std::fs::remove_dir_all(&out).unwrap();
}

#[test]
fn digest_is_the_same_on_one_and_two_threads() {
    let (_, a) = drive(&scene(1), None);
    let (_, b) = drive(&scene(2), None);
    assert_eq!(a.summary["run"]["threads"], 1);
    assert_eq!(b.summary["run"]["threads"], 2);
    assert_eq!(
        a.summary["run"]["state_digest"],
        b.summary["run"]["state_digest"]
    );
    assert_eq!(a.history, b.history);
}

#[test]
fn no_projectile_gives_null_penetration_and_every_step_history() {
    let mut s = scene(1);
    s.projectile = None;
    s.reference = None;
    s.simulation.duration = 2e-5;
    s.output.history_interval = Some(0.0);
    let (sim, rec) = drive(&s, None);
    assert_eq!(rec.history.len() as u64, sim.step_count() + 1);
    assert!(rec.history.column("projectile_x").is_none());
    let js = &rec.summary;
    assert!(js["penetration"]["horizontal_m"].is_null());
    assert!(js["skidding"].is_null());
    assert!(js["projectile"]["final_velocity"].is_null());
    assert!(js.get("error").is_none());
}

#[test]
fn an_interrupted_run_writes_its_summary() {
    let s = scene(1);
    let out = scratch("interrupt");
    let mut sim = Simulation::new(&s, &case("")).unwrap();
    let plan = RunPlan::new(&s, &sim, Some(out.clone()));
    let rec = run(&mut sim, &plan, |_| ControlFlow::Break(())).unwrap();
    assert_eq!(rec.end, RunEnd::Interrupted);
    assert!(sim.time() < sim.duration());
    let js: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(js["run"]["interrupted"], true);
    assert_eq!(js["run"]["completed"], false);
    assert!(
        js["skidding"].is_null(),
        "a run cut short has not decided whether it skids"
    );
    std::fs::remove_dir_all(&out).unwrap();
}

#[test]
fn an_abort_still_writes_summary_history_and_last_snapshot() {
    let mut s = scene(1);
    s.projectile = None;
    s.reference = None;
    // Two grains overlapping by 0.4 of a radius: the overlap guard aborts at step 1.
    s.particles.truncate(1);
    let mut second = s.particles[0].clone();
    second.position[0] += 1.6 * second.radius;
    s.particles.push(second);
    let out = scratch("abort");
    let mut sim = Simulation::new(&s, &case("")).unwrap();
    let plan = RunPlan::new(&s, &sim, Some(out.clone()));
    let err = run(&mut sim, &plan, |_| ControlFlow::Continue(())).unwrap_err();
    let RunError::Engine { error, record } = err else {
        panic!("expected an engine abort");
    };
    assert!(error.to_string().contains("overlap"), "{error}");
    assert!(matches!(record.end, RunEnd::Aborted(_)));
    let js: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert!(js["run"]["aborted"].as_str().unwrap().contains("overlap"));
    assert_eq!(js["run"]["steps"], 1);
    let h = soilpen_core::output::History::read(&out.join("history.csv")).unwrap();
    assert_eq!(h.len(), 2, "the start and the aborting step");
    assert_eq!(record.snapshots, 2, "the start and the last state");
    assert!(out.join("snapshots/particles_000001.vtp").is_file());
    std::fs::remove_dir_all(&out).unwrap();
}
