//! `soilpen check SCENE`: validate and assemble a scene and print what a run
//! would cost — particle count, time step and what limits it, memory and run
//! time estimates — without running it.

use crate::run_cmd::load_scene;
use soilpen_core::bed::{self, BedReport, BedStatus};
use soilpen_core::output::formulas::{FormulaImpact, FormulasPlan};
use soilpen_core::output::runner::surface_of;
use soilpen_core::scene::FragmentModel;
use soilpen_core::{EngineError, Simulation};
use std::path::Path;
use std::path::PathBuf;

/// Particle-steps per second per thread assumed for the run-time estimate
/// (a conservative figure from the bundled benchmark bed; see the README).
const NOMINAL_RATE_PER_THREAD: f64 = 2.0e6;

/// Options of `soilpen check`.
#[derive(Debug, clap::Args)]
pub struct CheckArgs {
    /// Scene file (TOML).
    pub scene: PathBuf,
    /// Worker threads to plan for (overrides simulation.threads).
    #[arg(long)]
    pub threads: Option<usize>,
}

/// Runs the command; the error string is printed by `main`.
pub fn run(args: &CheckArgs) -> Result<(), String> {
    let (scene, base) = load_scene(&args.scene, args.threads)?;
    match bed::status(&scene, &base).map_err(|e| e.to_string())? {
        None => {}
        Some((path, BedStatus::Ready(report))) => print_bed(&path, &report),
        Some((
            path,
            BedStatus::NotGenerated {
                estimated_particles,
                reason,
            },
        )) => {
            // Assembling would generate the bed (minutes): report the plan only.
            println!("scene                {} (valid)", args.scene.display());
            println!(
                "bed                  not generated yet, run will generate it (~{estimated_particles} particles) at {} ({reason})",
                path.display()
            );
            println!(
                "particles            ~{} (bed) + {} listed",
                estimated_particles,
                scene.particles.len()
            );
            println!("duration             {:.4e} s", scene.simulation.duration);
            println!("dt                   known once the bed exists (its smallest grains set it)");
            return Ok(());
        }
    }
    let sim =
        Simulation::new(&scene, &base).map_err(|e| e.in_scene_file(&args.scene).to_string())?;
    let n = sim.radii().len() as f64;
    let steps = (sim.duration() / sim.dt()).ceil();
    let threads = sim.threads().max(1) as f64;
    println!("scene                {} (valid)", args.scene.display());
    println!("particles            {}", sim.radii().len());
    println!("materials            {}", scene.materials.len());
    let container = scene
        .bed
        .as_ref()
        .map_or(0, |b| b.container_walls(b.max[2]).len());
    println!("walls                {}", scene.walls.len() + container);
    println!("duration             {:.4e} s", sim.duration());
    println!(
        "dt                   {:.4e} s  ({})",
        sim.dt(),
        sim.dt_reason()
    );
    if let Some((c, what)) = sim.stiffest_contact() {
        println!(
            "impact contact       {:.1} steps per Hertz contact ({what}; {:.3e} s); stiffest state: {} mode at overlap/r {:.3}, critical step {:.3e} s = {:.2} × dt",
            c.contact_time / sim.dt(),
            c.contact_time,
            c.mode,
            c.overlap_ratio,
            c.dt,
            c.dt / sim.dt()
        );
    }
    for c in &scene.crushing {
        let into = match c.fragments {
            FragmentModel::Lump => format!("radius × {}", c.lump_ratio()),
            FragmentModel::Split => format!(
                "two fragments of radius × {:.3}, its density",
                soilpen_core::crushing::FRAGMENT_RATIO
            ),
        };
        println!(
            "crushing             {}: a grain of diameter d crushes above {:.3e} Pa × d² ({into}, down to {} × its smallest)",
            c.material, c.strength, c.min_radius_ratio
        );
    }
    println!("steps                {steps:.0}");
    println!("contacts at start    {}", sim.contact_count());
    println!(
        "memory               {:.2} MiB ({:.0} bytes per particle as assembled)",
        n * sim.bytes_per_particle() / (1024.0 * 1024.0),
        sim.bytes_per_particle()
    );
    println!(
        "run time (estimate)  {:.1} s on {} threads (at {:.1e} particle-steps/s per thread)",
        n * steps / (NOMINAL_RATE_PER_THREAD * threads),
        sim.threads(),
        NOMINAL_RATE_PER_THREAD
    );
    if let (Some(f), Some(p), Some(mass), Some(v)) = (
        &scene.formulas,
        &scene.projectile,
        sim.projectile_mass(),
        sim.projectile_velocity(),
    ) {
        let plan = FormulasPlan::new(f, p)
            .map_err(|e| EngineError::from(e).in_scene_file(&args.scene).to_string())?;
        let imp = FormulaImpact {
            mass,
            velocity: v.into(),
            surface_normal: surface_of(&scene, &sim).map(|s| s.normal),
        };
        crate::run_cmd::print_formulas(&plan.json(&imp, None));
    }
    Ok(())
}

fn print_bed(path: &Path, r: &BedReport) {
    println!(
        "bed                  {} grains from {} (generated in {:.1} s)",
        r.particles,
        path.display(),
        r.wall_time_s
    );
    println!(
        "bed density          {:.1} kg/m³ (target {:.1}, {:+.2} %), solid fraction {:.3}",
        r.bulk_density,
        r.target_density,
        100.0 * r.relative_error,
        r.solid_fraction
    );
    let profile: Vec<String> = r
        .profile
        .iter()
        .map(|s| format!("{:.0}", s.density))
        .collect();
    println!(
        "bed profile          {} kg/m³ (bottom to top)",
        profile.join(" ")
    );
    if let Some(x) = &r.relaxation {
        println!(
            "bed relaxation       at E = {:.3e} Pa: {} resets, {} steps ({:.2} ms); elastic {:.3e} → {:.3e} J, largest overlap/r {:.2e} → {:.2e}{}",
            x.youngs_modulus,
            x.resets,
            x.steps,
            1e3 * x.time,
            x.elastic_before,
            x.elastic_after,
            x.max_overlap_before,
            x.max_overlap_after,
            if x.converged { "" } else { " (not converged)" }
        );
    }
    for w in &r.warnings {
        println!("bed warning: {w}");
    }
}
