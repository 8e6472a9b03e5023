//! `soilpen study SCENE --vary KEY=V1,V2 [--vary ...]`: run a scene over a
//! grid of settings with the core study engine ([`soilpen_core::study`]) and
//! print error against wall time per variant, the Pareto front and the best
//! setting within `--budget`; `study.csv` and `study.json` go into the study
//! directory (`--out`, default `out/<scene stem>-study`), each variant's run
//! into `variants/<name>/` under it.
//!
//! `soilpen study --stability [DIR]` runs the stability suite (default
//! `cases/stability`, see [`soilpen_core::study::stability`]) and prints its
//! table; it fails if a member is unstable.
//!
//! Every variant is built and validated before anything runs: an unknown
//! key, an empty list, a value out of range, a missing reference or a
//! directory holding someone else's files stop the study with nothing run
//! and nothing overwritten.

use soilpen_core::study::stability::{run_case, suite, StabilityRow};
use soilpen_core::study::{StudyPlan, StudyReport, VariantResult, Vary};
use std::path::{Path, PathBuf};

/// Options of `soilpen study`.
#[derive(Debug, clap::Args)]
pub struct StudyArgs {
    /// Scene file (TOML); with --stability, the suite directory (default cases/stability).
    pub scene: Option<PathBuf>,
    /// Run the stability suite and print its table (case, dt and why, energy error, max overlap, steps per contact at the peak speed, verdict).
    #[arg(long)]
    pub stability: bool,
    /// A scene key and its values: KEY=V1,V2,... (e.g. simulation.dt_safety=0.05,0.1,0.2). Repeat for a grid.
    #[arg(long, value_name = "KEY=V1,V2,...")]
    pub vary: Vec<String>,
    /// What errors are measured against: scene (its [reference]), hertz (analytic, two-body scenes), bar (elastic bar on a rigid wall: 2L/c0, rebound v0), finest (the finest variant: an estimate), or a TOML file with a [reference] table. Default: the scene's [reference], else finest.
    #[arg(long)]
    pub reference: Option<String>,
    /// Study directory (default: out/<scene name>-study).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Variants run at once; each gets cores / jobs threads.
    #[arg(long, default_value_t = 1)]
    pub jobs: usize,
    /// Wall-time budget per run [s]: name the most accurate variant within it.
    #[arg(long)]
    pub budget: Option<f64>,
    /// No per-variant lines while running.
    #[arg(long)]
    pub quiet: bool,
}

fn default_out(scene: &Path) -> PathBuf {
    let stem = scene
        .file_stem()
        .map(|s| s.to_string_lossy().to_string())
        .unwrap_or_else(|| "scene".into());
    PathBuf::from("out").join(format!("{stem}-study"))
}

fn num(x: Option<f64>, prec: usize) -> String {
    x.map_or("-".into(), |x| format!("{x:.prec$e}"))
}

/// Prints the study table (one line per variant) and the front.
pub fn print_report(r: &StudyReport) {
    let mut head: Vec<String> = r.keys.clone();
    head.extend(
        [
            "error",
            "wall_time_s",
            "particles",
            "steps/s·particle",
            "front",
            "status",
        ]
        .map(String::from),
    );
    println!("{}", head.join("  "));
    for v in &r.variants {
        let mut row: Vec<String> = v.values.iter().map(|x| format!("{x}")).collect();
        row.push(if r.reference_variant.as_deref() == Some(&v.name) {
            "(reference)".into()
        } else {
            num(v.error, 3)
        });
        row.push(num(v.wall_time_s, 3));
        row.push(v.particles.map_or("-".into(), |p| p.to_string()));
        row.push(num(v.particle_steps_per_s, 3));
        row.push(if v.on_front { "*".into() } else { "".into() });
        row.push(v.status.clone());
        println!("{}", row.join("  "));
    }
    println!("reference: {}", r.reference);
    if r.estimate {
        println!(
            "note: errors are estimates against the finest variant, not against a measurement"
        );
    }
    println!("pareto front (fastest first): {}", r.front.join(", "));
    if let Some(b) = r.budget_s {
        match &r.best {
            Some(name) => {
                let v = r.variants.iter().find(|v| &v.name == name);
                let setting = v
                    .map(|v| {
                        r.keys
                            .iter()
                            .zip(&v.values)
                            .map(|(k, x)| format!("{k}={x}"))
                            .collect::<Vec<_>>()
                            .join(", ")
                    })
                    .unwrap_or_default();
                println!("best within {b} s: {name} ({setting})");
            }
            None => println!("best within {b} s: none (every variant took longer or failed)"),
        }
    }
}

fn print_stability_row(r: &StabilityRow) {
    let f = |x: Option<f64>, p: usize| x.map_or("-".to_string(), |x| format!("{x:.p$e}"));
    let steps = r
        .steps_per_contact
        .map_or("-".to_string(), |x| format!("{x:.1}"));
    println!(
        "{:<26} {:>10} {:>10} {:>10} {:>9} {:>9}  {}  [{}]",
        r.case,
        f(r.dt, 3),
        f(r.energy_error, 2),
        r.max_overlap.map_or("-".to_string(), |x| format!("{x:.4}")),
        f(r.peak_speed, 2),
        steps,
        r.verdict,
        r.dt_reason
    );
}

/// `--stability`: runs the suite, prints the table, fails on an unstable member.
fn stability(dir: &Path) -> Result<(), String> {
    let cases = suite(dir).map_err(|e| e.to_string())?;
    println!(
        "{:<26} {:>10} {:>10} {:>10} {:>9} {:>9}  verdict  [dt: what limited it]",
        "case", "dt [s]", "energy err", "max δ/R", "v_peak", "steps/tc"
    );
    let mut unstable = Vec::new();
    for c in &cases {
        let row = run_case(c).map_err(|e| e.to_string())?;
        print_stability_row(&row);
        if row.verdict.starts_with("UNSTABLE") {
            unstable.push(row.case.clone());
        }
    }
    println!("energy err: |balance| / input energy; max δ/R: largest overlap / radius over all steps; steps/tc: Hertz contact time at 2 × the peak speed over dt");
    if unstable.is_empty() {
        Ok(())
    } else {
        Err(format!("unstable members: {}", unstable.join(", ")))
    }
}

/// Runs the command; the error string is printed by `main`.
pub fn run(args: &StudyArgs) -> Result<(), String> {
    if args.stability {
        let dir = args
            .scene
            .clone()
            .unwrap_or_else(|| PathBuf::from("cases/stability"));
        return stability(&dir);
    }
    let Some(scene) = args.scene.as_deref() else {
        return Err(
            "name a scene: soilpen study SCENE --vary KEY=V1,V2,... (or --stability)".into(),
        );
    };
    let vary = args
        .vary
        .iter()
        .map(|a| Vary::parse(a))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| e.to_string())?;
    if let Some(b) = args.budget.filter(|b| !(b.is_finite() && *b > 0.0)) {
        return Err(format!(
            "--budget {b}: expected a positive number of seconds"
        ));
    }
    let plan = StudyPlan::new(scene, vary, args.reference.as_deref()).map_err(|e| e.to_string())?;
    let out = args.out.clone().unwrap_or_else(|| default_out(scene));
    let quiet = args.quiet;
    let report = plan
        .run(&out, args.jobs, args.budget, |v: &VariantResult| {
            if !quiet {
                eprintln!(
                    "{}: {} in {} s",
                    v.name,
                    v.status,
                    v.wall_time_s.map_or("-".into(), |w| format!("{w:.3}"))
                );
            }
        })
        .map_err(|e| e.to_string())?;
    report.write(&out).map_err(|e| e.to_string())?;
    print_report(&report);
    println!("study: {}", out.join("study.csv").display());
    Ok(())
}
