//! `soilpen study` end to end on tiny two-sphere scenes (seconds): the
//! Hertz collision converges in dt at second order against the analytic
//! contact time, outputs are pinned, jobs do not change results, and bad
//! input (unknown key, empty list, non-numeric value, value out of range,
//! missing reference, someone else's directory) is refused with nothing run
//! and nothing overwritten; an FE bar against element size converges towards
//! the plane-wave solution.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn soilpen() -> Command {
    Command::new(env!("CARGO_BIN_EXE_soilpen"))
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("soilpen-study-cli-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn hertz_case() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../cases/studies/hertz_dt.toml")
}

fn study(args: &[&str]) -> Output {
    soilpen().arg("study").args(args).output().unwrap()
}

fn text(o: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

/// study.csv as (header, rows of cells).
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let t = std::fs::read_to_string(path).unwrap();
    let mut lines = t
        .lines()
        .map(|l| l.split(',').map(String::from).collect::<Vec<_>>());
    let head = lines.next().unwrap();
    (head, lines.collect())
}

fn col(head: &[String], rows: &[Vec<String>], name: &str) -> Vec<f64> {
    let i = head
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("{name} in {head:?}"));
    rows.iter()
        .map(|r| r[i].parse().unwrap_or(f64::NAN))
        .collect()
}

#[test]
fn hertz_collision_error_is_second_order_in_dt() {
    let out = scratch("hertz");
    let o = study(&[
        hertz_case().to_str().unwrap(),
        "--reference",
        "hertz",
        "--vary",
        "simulation.dt=1.6e-6,8e-7,4e-7,2e-7",
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let (head, rows) = read_csv(&out.join("study.csv"));
    // Pinned columns first: the varied key, then the four named ones.
    assert_eq!(
        head[..5],
        [
            "simulation.dt",
            "error",
            "wall_time_s",
            "particles",
            "particle_steps_per_s"
        ]
    );
    assert_eq!(rows.len(), 4);
    assert!(col(&head, &rows, "particles").iter().all(|&p| p == 2.0));
    let err = col(&head, &rows, "error");
    // Halving dt: a second-order method divides the error by 4 (order 2).
    // Velocity Verlet on the smooth Hertz law gives 1.99–2.04 here; the
    // window 1.8–2.2 fails a first-order (1) or an unconverged result.
    let orders: Vec<f64> = err.windows(2).map(|w| (w[0] / w[1]).log2()).collect();
    assert!(
        orders.iter().all(|&p| (1.8..2.2).contains(&p)),
        "{err:?} {orders:?}"
    );
    // At 1.6e-6 s (25 steps per contact) the contact time is already within 0.1 %.
    assert!(err[0] < 1e-3, "{err:?}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("study.json")).unwrap()).unwrap();
    assert_eq!(json["soilpen_study"], 1);
    assert_eq!(json["estimate"], false);
    assert!(json["reference"].as_str().unwrap().contains("Hertz"));
    // The analytic contact time of the pair (R* = 5 mm, m* = m/2, E* = 2.5e10 Pa, 20 m/s).
    let t_ref = json["reference_values"]["contact_time_s"].as_f64().unwrap();
    let (r, rho, es, v) = (5.0e-3f64, 2800.0, 2.5e10, 20.0);
    let m = rho * 4.0 / 3.0 * std::f64::consts::PI * (2.0 * r).powi(3) / 2.0;
    let d = (15.0 * m * v * v / (16.0 * es * r.sqrt())).powf(0.4);
    assert!((t_ref - 2.0 * d / v * 1.4716375921623523).abs() < 1e-12 * t_ref);
    assert!(out.join("variants/v003/summary.json").is_file());
    assert!(out.join("variants/v003/scene.toml").is_file());
    // Its own directory is reused by a second study.
    let again = study(&[
        hertz_case().to_str().unwrap(),
        "--vary",
        "simulation.dt=4e-7",
        "--reference",
        "hertz",
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(again.status.success(), "{}", text(&again));
    std::fs::remove_dir_all(&out).unwrap();
}

#[test]
fn finest_reference_is_flagged_and_jobs_do_not_change_results() {
    let mut seen = Vec::new();
    for jobs in ["1", "2"] {
        let out = scratch(&format!("finest-{jobs}"));
        let o = study(&[
            hertz_case().to_str().unwrap(),
            "--vary",
            "simulation.dt=8e-7,4e-7,2e-7",
            "--jobs",
            jobs,
            "--budget",
            "1000",
            "--out",
            out.to_str().unwrap(),
        ]);
        let t = text(&o);
        assert!(o.status.success(), "{t}");
        assert!(t.contains("estimates against the finest variant"), "{t}");
        assert!(t.contains("best within 1000 s"), "{t}");
        let (head, rows) = read_csv(&out.join("study.csv"));
        let err = col(&head, &rows, "error");
        // The finest variant (2e-7 s) is the reference: no error of its own;
        // the others are the Richardson-type estimate, still ~4x per halving.
        assert!(
            err[2].is_nan() && err[0] > err[1] && err[1] > 0.0,
            "{err:?}"
        );
        seen.push(col(&head, &rows, "contact_time_s"));
        let json: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("study.json")).unwrap())
                .unwrap();
        assert_eq!(json["estimate"], true);
        assert_eq!(json["reference_variant"], "v002");
        std::fs::remove_dir_all(&out).unwrap();
    }
    // Threads do not change a deterministic run: the same contact times bit for bit.
    assert_eq!(seen[0], seen[1]);
}

#[test]
fn bad_input_is_refused_before_anything_runs() {
    let out = scratch("bad");
    let scene = hertz_case();
    let s = scene.to_str().unwrap();
    let dir = out.join("study");
    let d = dir.to_str().unwrap();
    for (vary, reference, want) in [
        (
            "simulation.dt_safty=0.1",
            "hertz",
            "close valid keys: simulation.dt_safety",
        ),
        ("simulation.dt=", "hertz", "no values"),
        (
            "simulation.dt=1e-7,fast",
            "hertz",
            "`fast` is not a finite number",
        ),
        (
            "simulation.dt_safety=0.1,2",
            "hertz",
            "`simulation.dt_safety`: 2 is not valid",
        ),
        ("simulation.threads=1.5", "hertz", "takes integers"),
        (
            "simulation.dt=1e-7",
            "no_such_reference.toml",
            "neither scene, hertz, bar, finest nor an existing file",
        ),
        ("simulation.dt=1e-7", "scene", "has no [reference] table"),
        (
            "simulation.dt=1e-7",
            "bar",
            "--reference bar: needs a [projectile]",
        ),
    ] {
        let o = study(&[s, "--vary", vary, "--reference", reference, "--out", d]);
        let t = text(&o);
        assert!(!o.status.success(), "{vary}: {t}");
        assert!(t.contains(want), "{vary}: {t}");
        assert!(!dir.exists(), "{vary}: nothing written");
    }
    // Someone else's directory: refused, their file intact, nothing run.
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("results.xlsx"), "mine").unwrap();
    let o = study(&[
        s,
        "--vary",
        "simulation.dt=4e-7",
        "--reference",
        "hertz",
        "--out",
        d,
    ]);
    let t = text(&o);
    assert!(!o.status.success() && t.contains("did not write"), "{t}");
    assert_eq!(
        std::fs::read_to_string(dir.join("results.xlsx")).unwrap(),
        "mine"
    );
    assert!(!dir.join("variants").exists() && !dir.join("study.csv").exists());
    std::fs::remove_dir_all(&out).unwrap();
}

#[test]
fn a_time_step_above_the_limit_is_a_refused_variant() {
    let out = scratch("refused");
    let o = study(&[
        hertz_case().to_str().unwrap(),
        "--vary",
        "simulation.dt=1e-3,4e-7",
        "--reference",
        "hertz",
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    let t = text(&o);
    assert!(o.status.success(), "{t}");
    assert!(t.contains("refused:") && t.contains("limit"), "{t}");
    let (head, rows) = read_csv(&out.join("study.csv"));
    let err = col(&head, &rows, "error");
    assert!(err[0].is_nan() && err[1] < 1e-4, "{err:?}");
    std::fs::remove_dir_all(&out).unwrap();
}

#[test]
fn elastic_bar_converges_in_element_size_towards_the_plane_wave_solution() {
    let out = scratch("bar");
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../cases/studies/elastic_bar.toml");
    let dir = out.join("study");
    let o = study(&[
        scene.to_str().unwrap(),
        "--vary",
        "projectile.element_size=0.005,0.0025",
        "--reference",
        "bar",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let (head, rows) = read_csv(&dir.join("study.csv"));
    let t = col(&head, &rows, "error_contact_time_s");
    let v = col(&head, &rows, "error_rebound_speed_m_s");
    // Measured +2.9 % / +2.0 % (contact time) and -5.0 % / -4.0 % (rebound);
    // at 1.25 and 0.83 mm they level off at +1.6 % and -3.6 % (docs/studies.md):
    // the plane-wave reference ignores the lateral inertia of a bar with
    // L/D = 10 (Pochhammer-Chree dispersion lengthens the contact and leaves
    // vibration in the bar), so the tolerances are the plateau plus the
    // front's smear over ~3 elements of the coarser mesh.
    assert!(t[0] > 0.0 && t[0] < 0.035 && t[1] < t[0], "{t:?}");
    assert!(
        v[0] < 0.0 && v[0] > -0.06 && v[1].abs() < v[0].abs(),
        "{v:?}"
    );
    std::fs::remove_dir_all(&out).unwrap();
}
