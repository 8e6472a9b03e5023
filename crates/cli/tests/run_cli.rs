//! `soilpen run` and `soilpen check` end to end: outputs written, output
//! directory rules (foreign files, a file in place of a directory),
//! checkpoint and `--resume` (bit-identical end, refusals), refused scenes
//! (unreachable bed density, projectile inside the bed) leaving earlier
//! outputs alone, a bed reported as not generated yet.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn soilpen() -> Command {
    Command::new(env!("CARGO_BIN_EXE_soilpen"))
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("soilpen-run-cli-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Two glass spheres colliding head on; 2e-5 s of simulated time.
const SCENE: &str = r#"[simulation]
duration = 2.0e-5
gravity = [0.0, 0.0, 0.0]
threads = 1

[[materials]]
name = "glass"
youngs_modulus = 4.8e10
poisson_ratio = 0.2
density = 2800.0

[[interactions]]
materials = ["glass", "glass"]
model = "hertz-mindlin"
restitution = 0.9

[[particles]]
position = [-0.0101, 0.0, 0.0]
velocity = [10.0, 0.0, 0.0]
radius = 0.01
material = "glass"

[[particles]]
position = [0.0101, 0.0, 0.0]
velocity = [-10.0, 0.0, 0.0]
radius = 0.01
material = "glass"

[output]
history_interval = 5.0e-6
snapshot_interval = 1.0e-5
"#;

/// [`SCENE`] without its particles, under gravity, with a `[bed]` denser
/// than its grains can pour: glass (2800 kg/m³) without friction pours to
/// ~1590 kg/m³, so 2500 is out of reach.
fn unreachable_bed() -> String {
    let head = &SCENE[..SCENE.find("[[particles]]").unwrap()];
    head.replace("gravity = [0.0, 0.0, 0.0]", "gravity = [0.0, 0.0, -9.81]") + &glass_bed(2500.0)
}

/// A `[bed]` of glass grains (radii 1 to 1.3 mm, uniform) filling
/// 12 × 12 × 10 mm to `target_density` (kg/m³).
fn glass_bed(target_density: f64) -> String {
    format!(
        r#"
[bed]
min = [0.0, 0.0, 0.0]
max = [0.012, 0.012, 0.01]
material = "glass"
target_density = {target_density:?}

[bed.radii]
distribution = "uniform"
radius_min = 1.0e-3
radius_max = 1.3e-3
"#
    )
}

fn write_scene(dir: &Path, text: &str) -> PathBuf {
    let p = dir.join("two.toml");
    std::fs::write(&p, text).unwrap();
    p
}

fn run(args: &[&str]) -> Output {
    soilpen().args(args).output().unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).to_string()
}

#[test]
fn run_writes_summary_history_and_snapshots() {
    let d = scratch("ok");
    let scene = write_scene(&d, SCENE);
    let out = d.join("res");
    let o = run(&[
        "run",
        scene.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let js: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(js["run"]["particles"], 2);
    assert_eq!(js["run"]["completed"], true);
    assert!(js["penetration"]["horizontal_m"].is_null());
    assert!(out.join("history.csv").is_file());
    assert!(out.join("snapshots.pvd").is_file());
    assert!(out.join("snapshots/particles_000002.vtp").is_file());
    // Running again into its own directory is fine.
    let o = run(&[
        "run",
        scene.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn output_dir_from_the_scene_is_relative_to_the_scene_file() {
    let d = scratch("scene-dir");
    let scene = write_scene(
        &d,
        &SCENE.replace("[output]\n", "[output]\ndir = \"results/two\"\n"),
    );
    let o = run(&["run", scene.to_str().unwrap(), "--quiet"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(d.join("results/two/summary.json").is_file());
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn a_directory_with_foreign_files_is_refused_and_left_alone() {
    let d = scratch("foreign");
    let scene = write_scene(&d, SCENE);
    let out = d.join("thesis");
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(out.join("chapter1.tex"), "precious").unwrap();
    let o = run(&[
        "run",
        scene.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(!o.status.success());
    let e = stderr(&o);
    assert!(e.contains("did not write") && e.contains("thesis"), "{e}");
    let names: Vec<_> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names, ["chapter1.tex"]);
    assert_eq!(
        std::fs::read_to_string(out.join("chapter1.tex")).unwrap(),
        "precious"
    );
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn a_file_in_place_of_the_directory_is_refused() {
    let d = scratch("file");
    let scene = write_scene(&d, SCENE);
    let out = d.join("results");
    std::fs::write(&out, "a file").unwrap();
    let o = run(&[
        "run",
        scene.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(!o.status.success());
    let e = stderr(&o);
    assert!(e.contains("is not a directory"), "{e}");
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "a file");
    std::fs::remove_dir_all(&d).unwrap();
}

fn digest(dir: &Path) -> String {
    let text = std::fs::read_to_string(dir.join("summary.json")).unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["run"]["state_digest"].as_str().unwrap().to_string()
}

#[test]
fn resume_ends_as_the_uninterrupted_run_and_refuses_what_it_cannot_use() {
    let d = scratch("checkpoint");
    let with = |extra: &str| SCENE.replace("[output]\n", &format!("[output]\n{extra}"));
    let scene = write_scene(&d, &with("checkpoint_interval = 1.5e-5\n"));
    let s = scene.to_str().unwrap();
    let (whole, part) = (d.join("whole"), d.join("part"));
    let o = run(&["run", s, "--out", whole.to_str().unwrap(), "--quiet"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(whole.join("checkpoint/state.bin").is_file());
    // A run killed after its checkpoint: the output directory as it was
    // then (the checkpoint at 1.5e-5 s of 2e-5 s), without the later files.
    std::fs::create_dir_all(part.join("checkpoint")).unwrap();
    for f in [".soilpen-output", "checkpoint/state.bin"] {
        std::fs::copy(whole.join(f), part.join(f)).unwrap();
    }
    let p = part.to_str().unwrap();
    let o = run(&["run", s, "--resume", p, "--threads", "2", "--quiet"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(digest(&whole), digest(&part));
    let text = std::fs::read_to_string(part.join("summary.json")).unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let (from, steps) = (&v["run"]["resumed_from_step"], &v["run"]["steps"]);
    assert!(
        from.as_u64().unwrap() > 0 && steps.as_u64().unwrap() > 0,
        "{from} {steps}"
    );
    assert_eq!(
        std::fs::read(whole.join("history.csv")).unwrap(),
        std::fs::read(part.join("history.csv")).unwrap()
    );
    // --out naming another directory than --resume.
    let o = run(&["run", s, "--resume", p, "--out", "elsewhere", "--quiet"]);
    assert!(!o.status.success());
    assert!(
        stderr(&o).contains("different directories"),
        "{}",
        stderr(&o)
    );
    // A changed scene.
    let changed = write_scene(
        &d,
        &with("checkpoint_interval = 1.5e-5\n").replace("restitution = 0.9", "restitution = 0.8"),
    );
    let o = run(&["run", changed.to_str().unwrap(), "--resume", p, "--quiet"]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("different scene"), "{}", stderr(&o));
    // No checkpoint: a directory of a run without checkpoints, and none at all.
    let plain_scene = write_scene(&d, SCENE);
    let plain = d.join("plain");
    let ps = plain_scene.to_str().unwrap();
    let o = run(&["run", ps, "--out", plain.to_str().unwrap(), "--quiet"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let summary = std::fs::read(plain.join("summary.json")).unwrap();
    let o = run(&["run", ps, "--resume", plain.to_str().unwrap(), "--quiet"]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("no checkpoint in"), "{}", stderr(&o));
    assert_eq!(std::fs::read(plain.join("summary.json")).unwrap(), summary);
    let missing = d.join("missing");
    let o = run(&["run", ps, "--resume", missing.to_str().unwrap(), "--quiet"]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("does not exist"), "{}", stderr(&o));
    assert!(!missing.exists());
    // A truncated checkpoint.
    let ck = part.join("checkpoint/state.bin");
    let bytes = std::fs::read(&ck).unwrap();
    std::fs::write(&ck, &bytes[..bytes.len() - 1]).unwrap();
    let o = run(&["run", s, "--resume", p, "--quiet"]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("is damaged"), "{}", stderr(&o));
    assert_eq!(std::fs::read(&ck).unwrap(), &bytes[..bytes.len() - 1]);
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn check_reports_a_bed_not_generated_yet_without_generating_it() {
    let d = scratch("bed");
    let bed = glass_bed(1500.0);
    let scene = write_scene(&d, &format!("{SCENE}{bed}"));
    let o = run(&["check", scene.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.contains("not generated yet, run will generate it (~"),
        "{text}"
    );
    assert!(
        !d.join("generated").exists(),
        "check must not generate the bed"
    );
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn refused_scenes_exit_non_zero_and_leave_earlier_outputs_alone() {
    let d = scratch("refused");
    let out = d.join("res");
    let o_str = out.to_str().unwrap();
    let good = write_scene(&d, SCENE);
    let o = run(&["run", good.to_str().unwrap(), "--out", o_str, "--quiet"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let before = std::fs::read(out.join("summary.json")).unwrap();
    let bed = unreachable_bed();
    // A projectile starting inside a particle.
    let inside = format!(
        "{SCENE}\n[projectile]\nkind = \"rigid\"\nmaterial = \"glass\"\nshape = \"sphere\"\ndiameter = 0.01\nposition = [-0.0101, 0.0, 0.004]\nvelocity = [0.0, 0.0, 0.0]\n"
    );
    for (text, says) in [(bed, "cannot be reached"), (inside, "inside the bed")] {
        let scene = write_scene(&d, &text);
        let o = run(&["run", scene.to_str().unwrap(), "--out", o_str, "--quiet"]);
        assert!(!o.status.success());
        assert!(stderr(&o).contains(says), "{}", stderr(&o));
        assert_eq!(std::fs::read(out.join("summary.json")).unwrap(), before);
    }
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn an_unreachable_bed_density_names_the_scene_file_line_key_and_range() {
    let d = scratch("unreachable");
    let text = unreachable_bed();
    let line = 1 + text
        .lines()
        .position(|l| l.starts_with("target_density"))
        .unwrap();
    let scene = write_scene(&d, &text);
    let out = d.join("res");
    for cmd in ["run", "check"] {
        let mut args = vec![cmd, scene.to_str().unwrap()];
        if cmd == "run" {
            args.extend(["--out", out.to_str().unwrap(), "--quiet"]);
        }
        let o = run(&args);
        let err = stderr(&o);
        if cmd == "check" && o.status.success() {
            // `check` does not generate a bed, so it cannot know yet.
            continue;
        }
        assert!(!o.status.success(), "{cmd}: {err}");
        // The file and line of the key, not `<scene>`; the key; what is valid.
        let place = format!("{}:{line}:", scene.display());
        assert!(err.contains(&place), "{cmd}: {err} (wanted {place})");
        assert!(!err.contains("<scene>"), "{cmd}: {err}");
        assert!(err.contains("`bed.target_density`"), "{cmd}: {err}");
        assert!(
            err.contains("cannot be reached")
                && (err.contains("expected a target") || err.contains("raise bed.")),
            "{cmd}: {err}"
        );
    }
    std::fs::remove_dir_all(&d).unwrap();
}
