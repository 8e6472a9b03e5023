//! Checkpoint and resume: a run stopped at a checkpoint and resumed (on
//! another thread count) ends bit for bit as the uninterrupted run — state
//! digest, history.csv, snapshots, summary — with neighbour rebuilds and a
//! re-sort of the particle store between the checkpoint and the end; an
//! engine checkpoint taken mid-chunk restores every part of the state; a
//! killed checkpoint write leaves the earlier checkpoint usable; and every
//! bad resume (no directory, no checkpoint, another scene, a damaged or
//! truncated file) is refused with nothing on disk changed.
//!
//! The reference for "bit for bit" is the uninterrupted run itself: any
//! state the checkpoint missed (a history spring, a rebuild reference, the
//! candidate list, a sampling clock) changes some later bit.

mod common;
use common::*;
use soilpen_core::checkpoint::{CheckpointError, CheckpointFile};
use soilpen_core::output::{resume, run, RunEnd, RunError, RunPlan, RunRecord};
use soilpen_core::scene::Scene;
use soilpen_core::Simulation;
use std::collections::BTreeMap;
use std::ops::ControlFlow;
use std::path::{Path, PathBuf};

/// Friction, spring–dashpot rolling, box walls, a spinning ogive-nosed
/// cylinder falling into 2000 jostling grains.
fn scene_text() -> String {
    simulation(1.0e-3, Some(1.0e-6), None, 1)
        + &rolling_sand_in_steel_box(Some(0.05))
        + r#"[projectile]
kind = "rigid"
material = "steel"
shape = "cylinder"
diameter = 0.01
length = 0.02
nose = "ogive"
crh = 2.0
position = [0.0151, 0.0148, 0.037]
velocity = [0.3, 0.2, -10.0]
angular_velocity = [0.0, 0.0, 500.0]

[output]
history_interval = 5.0e-5
snapshot_interval = 2.5e-4
checkpoint_interval = 3.0e-4
"#
}

fn scene(threads: usize, grains: usize) -> Scene {
    let mut s = scene_from(&scene_text());
    s.simulation.threads = threads;
    fill_jostled_box(&mut s, grains);
    s
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("soilpen-ckpt-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn assemble(s: &Scene) -> Simulation {
    Simulation::new(s, Path::new(".")).expect("assembles")
}

/// Runs `s` into `out`, stopping after the first chunk that ends at or
/// after `stop_at` (a checkpoint is written there).
fn run_into(s: &Scene, out: &Path, stop_at: Option<u64>) -> (Simulation, RunRecord) {
    let mut sim = assemble(s);
    let plan = RunPlan::new(s, &sim, Some(out.to_path_buf()));
    let rec = run(&mut sim, &plan, |sim| match stop_at {
        Some(k) if sim.step_count() >= k => ControlFlow::Break(()),
        _ => ControlFlow::Continue(()),
    })
    .expect("runs");
    (sim, rec)
}

fn resume_into(s: &Scene, out: &Path) -> Result<(Simulation, RunRecord), RunError> {
    let mut sim = assemble(s);
    let plan = RunPlan::new(s, &sim, Some(out.to_path_buf()));
    let rec = resume(&mut sim, &plan, |_| ControlFlow::Continue(()))?;
    Ok((sim, rec))
}

/// Every file under `dir` (relative path → bytes).
fn files(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    let mut out = BTreeMap::new();
    if dir.is_file() {
        out.insert(PathBuf::new(), std::fs::read(dir).unwrap());
        return out;
    }
    let mut todo = vec![dir.to_path_buf()];
    while let Some(d) = todo.pop() {
        for e in std::fs::read_dir(&d).unwrap().flatten() {
            let p = e.path();
            if p.is_dir() {
                todo.push(p);
            } else {
                out.insert(
                    p.strip_prefix(dir).unwrap().to_path_buf(),
                    std::fs::read(&p).unwrap(),
                );
            }
        }
    }
    out
}

fn bits3(v: &[[f64; 3]]) -> Vec<[u64; 3]> {
    v.iter().map(|x| x.map(f64::to_bits)).collect()
}

#[test]
fn a_resumed_run_ends_bit_for_bit_as_the_uninterrupted_one() {
    let (a_dir, b_dir) = (scratch("whole"), scratch("resumed"));
    let (_, a) = run_into(&scene(1, 2000), &a_dir, None);
    assert_eq!(a.end, RunEnd::Completed);
    // Stopped at the first checkpoint (step 300 of 1000: the chunk ends
    // there), on one thread.
    let (b_sim, b) = run_into(&scene(1, 2000), &b_dir, Some(300));
    assert_eq!(b.end, RunEnd::Interrupted);
    let ckpt = b_dir.join("checkpoint/state.bin");
    let f = CheckpointFile::from_bytes(&std::fs::read(&ckpt).unwrap(), &ckpt).unwrap();
    let k = f.step;
    assert_eq!(k, 300);
    let (rebuilds_at_k, order_at_k) = (b_sim.rebuild_count(), b_sim.internal_order().to_vec());
    // A later checkpoint write killed before its rename: a truncated
    // temporary beside the good checkpoint.
    let bytes = std::fs::read(&ckpt).unwrap();
    let stale = b_dir.join("checkpoint/.state.bin.tmp-999999-0");
    std::fs::write(&stale, &bytes[..bytes.len() / 2]).unwrap();
    // Resumed on two threads.
    let (c_sim, c) = resume_into(&scene(2, 2000), &b_dir).expect("resumes");
    assert_eq!(c.end, RunEnd::Completed);
    assert!(!stale.exists(), "the stale temporary is cleared");
    println!(
        "checkpoint at step {k}; rebuilds {rebuilds_at_k} there, {} at the end; contacts {}",
        c_sim.rebuild_count(),
        c_sim.contact_count()
    );
    assert!(
        c_sim.rebuild_count() > rebuilds_at_k,
        "a neighbour rebuild after the checkpoint"
    );
    assert_ne!(
        c_sim.internal_order(),
        &order_at_k[..],
        "the store was re-sorted after the checkpoint"
    );
    assert!(c_sim.contact_count() > 0);
    let (sa, sc) = (&a.summary, &c.summary);
    assert_eq!(sa["run"]["state_digest"], sc["run"]["state_digest"]);
    assert_eq!(sc["run"]["threads"], 2);
    assert_eq!(sc["run"]["resumed_from_step"], k);
    assert_eq!(sc["run"]["steps"], 1000 - k);
    for key in [
        "penetration",
        "projectile",
        "energy",
        "warnings",
        "contacts",
        "skidding",
    ] {
        assert_eq!(sa[key], sc[key], "summary {key}");
    }
    let (fa, fc) = (files(&a_dir), files(&b_dir));
    for name in [
        "history.csv",
        "snapshots.pvd",
        "snapshots/particles_000004.vtp",
        "snapshots/projectile_000004.vtp",
    ] {
        let n = Path::new(name);
        assert!(fa.contains_key(n), "{name} written");
        assert!(fa[n] == fc[n], "{name} differs");
    }
    assert_eq!(a.history, c.history);
    std::fs::remove_dir_all(&a_dir).unwrap();
    std::fs::remove_dir_all(&b_dir).unwrap();
}

fn engine_state(sim: &Simulation) -> Vec<u64> {
    let mut v: Vec<u64> = [sim.positions(), sim.velocities(), sim.angular_velocities()]
        .iter()
        .flat_map(|a| bits3(a).into_iter().flatten())
        .collect();
    let e = sim.energy();
    v.extend(
        [
            e.kinetic,
            e.rotational,
            e.projectile_kinetic,
            e.elastic,
            e.damping,
            e.friction,
            e.rolling,
            e.gravity_work,
            e.balance,
        ]
        .map(f64::to_bits),
    );
    v.extend([
        sim.step_count(),
        sim.rebuild_count(),
        sim.contact_count() as u64,
    ]);
    v.extend(sim.internal_order().iter().map(|&i| i as u64));
    v
}

#[test]
fn a_run_stopped_between_checkpoints_resumes_from_where_it_stopped() {
    let (a_dir, b_dir) = (scratch("whole-small"), scratch("stopped"));
    let (_, a) = run_into(&scene(1, 300), &a_dir, None);
    // The first chunk ends at step 16, before the first checkpoint is due.
    let (_, b) = run_into(&scene(1, 300), &b_dir, Some(1));
    assert_eq!(b.end, RunEnd::Interrupted);
    assert_eq!(b.summary["skidding"], serde_json::Value::Null);
    let (_, c) = resume_into(&scene(1, 300), &b_dir).expect("resumes");
    assert_eq!(c.summary["run"]["resumed_from_step"], 16);
    assert_eq!(
        a.summary["run"]["state_digest"],
        c.summary["run"]["state_digest"]
    );
    assert_eq!(a.summary["penetration"], c.summary["penetration"]);
    assert_eq!(a.history, c.history);
    std::fs::remove_dir_all(&a_dir).unwrap();
    std::fs::remove_dir_all(&b_dir).unwrap();
}

#[test]
fn an_engine_checkpoint_mid_chunk_restores_every_part_of_the_state() {
    let s = scene(1, 2000);
    let mut whole = assemble(&s);
    whole.set_trajectory_interval(2e-5).unwrap();
    whole.step(1000).unwrap();
    let mut first = assemble(&s);
    first.set_trajectory_interval(2e-5).unwrap();
    first.step(437).unwrap();
    let f = first.checkpoint().unwrap();
    let bytes = f.to_bytes();
    let back = CheckpointFile::from_bytes(&bytes, Path::new("mem")).unwrap();
    let mut second = assemble(&scene(2, 2000));
    second.restore(&back, Path::new("mem")).unwrap();
    // The restored state checkpoints to the same bytes.
    assert!(second.checkpoint().unwrap().to_bytes() == bytes);
    assert!(
        !first.projectile_state().unwrap().history().is_empty(),
        "the projectile has contact history at the checkpoint"
    );
    second.step(563).unwrap();
    assert!(
        engine_state(&whole) == engine_state(&second),
        "state differs"
    );
    assert_eq!(whole.projectile_state(), second.projectile_state());
    assert_eq!(
        whole.projectile_trajectory(),
        second.projectile_trajectory()
    );
    assert_eq!(whole.warnings(), second.warnings());
}

#[test]
fn an_engine_checkpoint_keeps_the_plastic_contact_history() {
    // The same scene with the Thornton law (p_y = 10 MPa, grain–grain
    // yield overlap ≈ 4e-5 m, a Hertz impact at 10 m/s ≈ 4e-4 m) on both pairs: δ_max must survive the checkpoint, the
    // rebuilds after it and the thread change, bit for bit.
    let plastic = |threads| {
        let mut s = scene(threads, 2000);
        for it in &mut s.interactions {
            it.yield_pressure = Some(1.0e7);
        }
        s
    };
    let mut whole = assemble(&plastic(1));
    whole.step(1000).unwrap();
    let mut first = assemble(&plastic(1));
    first.step(437).unwrap();
    let bytes = first.checkpoint().unwrap().to_bytes();
    let back = CheckpointFile::from_bytes(&bytes, Path::new("mem")).unwrap();
    let mut second = assemble(&plastic(2));
    second.restore(&back, Path::new("mem")).unwrap();
    assert!(second.checkpoint().unwrap().to_bytes() == bytes);
    assert!(
        first
            .projectile_state()
            .unwrap()
            .history()
            .iter()
            .any(|h| h.4 > 0.0),
        "grains at the projectile face have yielded at the checkpoint"
    );
    let rebuilds = second.rebuild_count();
    second.step(563).unwrap();
    assert!(
        second.rebuild_count() > rebuilds,
        "a rebuild after the restore"
    );
    assert!(
        engine_state(&whole) == engine_state(&second),
        "state differs"
    );
    assert_eq!(whole.projectile_state(), second.projectile_state());
}

/// A small run with its checkpoint and outputs, for the fault tests.
fn small_run(name: &str) -> (Scene, PathBuf) {
    let mut s = scene(1, 300);
    s.simulation.duration = 4.0e-4;
    let d = scratch(name);
    let (_, rec) = run_into(&s, &d, None);
    assert_eq!(rec.end, RunEnd::Completed);
    assert!(d.join("checkpoint/state.bin").is_file());
    (s, d)
}

fn refused(s: &Scene, dir: &Path) -> CheckpointError {
    let before = dir.exists().then(|| files(dir));
    let e = match resume_into(s, dir) {
        Err(RunError::Checkpoint(e)) => e,
        Err(e) => panic!("not a checkpoint error: {e}"),
        Ok(_) => panic!("the resume must be refused"),
    };
    let after = dir.exists().then(|| files(dir));
    assert!(before == after, "files on disk changed: {e}");
    e
}

#[test]
fn a_resume_from_another_scene_is_refused_and_threads_may_change() {
    let (s, d) = small_run("scene");
    let mut other = s.clone();
    other.interactions[0].restitution = 0.6;
    let e = refused(&other, &d).to_string();
    assert!(
        e.contains("different scene") && e.contains("state.bin"),
        "{e}"
    );
    let mut moved = s.clone();
    moved.particles[7].position[2] += 1e-9;
    assert!(matches!(
        refused(&moved, &d),
        CheckpointError::SceneChanged { .. }
    ));
    // The thread count and the output directory are not part of the scene's identity.
    let mut threads = s.clone();
    threads.simulation.threads = 2;
    threads.output.dir = Some("elsewhere".into());
    let (_, rec) = resume_into(&threads, &d).expect("resumes on 2 threads");
    assert_eq!(rec.end, RunEnd::Completed);
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn no_directory_or_no_checkpoint_is_refused_with_nothing_written() {
    let s = scene(1, 50);
    let none = scratch("none");
    let e = refused(&s, &none).to_string();
    assert!(e.contains("does not exist"), "{e}");
    assert!(!none.exists(), "nothing created");
    // An output directory of a run without checkpoints.
    let mut plain = s.clone();
    plain.simulation.duration = 2.0e-5;
    plain.output.checkpoint_interval = None;
    let (_, rec) = run_into(&plain, &none, None);
    assert_eq!(rec.end, RunEnd::Completed);
    let e = refused(&plain, &none).to_string();
    assert!(
        e.contains("no checkpoint in") && e.contains("checkpoint_interval"),
        "{e}"
    );
    // A file in place of the directory.
    let file = none.join("summary.json");
    let e = refused(&plain, &file).to_string();
    assert!(e.contains("is not a directory"), "{e}");
    std::fs::remove_dir_all(&none).unwrap();
}

#[test]
fn a_damaged_or_truncated_checkpoint_is_refused_and_left_alone() {
    let (s, d) = small_run("damaged");
    let path = d.join("checkpoint/state.bin");
    let good = std::fs::read(&path).unwrap();
    let mut flipped = good.clone();
    flipped[good.len() / 2] ^= 0x10;
    for (what, bytes) in [
        ("flipped", flipped),
        ("truncated", good[..good.len() - 100].to_vec()),
        ("empty", Vec::new()),
    ] {
        std::fs::write(&path, &bytes).unwrap();
        let e = refused(&s, &d);
        assert!(matches!(e, CheckpointError::Damaged { .. }), "{what}: {e}");
        assert!(e.to_string().contains("state.bin"), "{e}");
    }
    // Put back, it resumes.
    std::fs::write(&path, &good).unwrap();
    assert!(resume_into(&s, &d).is_ok());
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn an_engine_checkpoint_keeps_the_crushed_grains() {
    // The same scene with a crushing rule weak enough (1 MPa: 4 N for a
    // 2 mm grain) that the projectile crushes grains before and after the
    // checkpoint: radii, inertias, the crush count and the crushing book
    // must survive it and the thread change, bit for bit.
    let crushing = |threads| {
        let mut s = scene(threads, 2000);
        s.crushing.push(soilpen_core::scene::CrushingSpec {
            fragments: soilpen_core::scene::FragmentModel::Lump,
            material: "sand".into(),
            strength: 1.0e6,
            radius_ratio: Some(0.5),
            min_radius_ratio: 0.25,
        });
        // Crushed grains (mass kept at half the radius) are squeezed past
        // the default 0.3 (as in the Koyanagi crushing cases).
        s.simulation.guards.overlap_abort = 0.9;
        s
    };
    let mut whole = assemble(&crushing(1));
    whole.step(1000).unwrap();
    let mut first = assemble(&crushing(1));
    first.step(437).unwrap();
    let at_checkpoint = first.crush_events();
    let bytes = first.checkpoint().unwrap().to_bytes();
    let back = CheckpointFile::from_bytes(&bytes, Path::new("mem")).unwrap();
    let mut second = assemble(&crushing(2));
    second.restore(&back, Path::new("mem")).unwrap();
    assert!(second.checkpoint().unwrap().to_bytes() == bytes);
    second.step(563).unwrap();
    println!(
        "crushes: {at_checkpoint} at the checkpoint, {} at the end",
        whole.crush_events()
    );
    assert!(at_checkpoint > 0, "grains crushed before the checkpoint");
    assert!(whole.crush_events() > at_checkpoint, "and after it");
    assert_eq!(whole.crush_events(), second.crush_events());
    assert_eq!(whole.radii(), second.radii());
    assert_eq!(whole.energy(), second.energy());
    assert!(
        engine_state(&whole) == engine_state(&second),
        "state differs"
    );
}
