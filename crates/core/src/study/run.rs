//! Running one variant through the run driver ([`crate::output::runner`])
//! into its own directory, and what it yields: measures, cost, status.
//!
//! Measures: `penetration.horizontal_m`, `vertical_m`, `normal_m`,
//! `max_normal_m` from `summary.json` (as `horizontal_m`, ...; after a
//! ricochet `horizontal_m` and `normal_m` are the largest depths reached,
//! the basis of the summary's own `error`, since the final ones describe
//! the projectile flying back out), the peak
//! projectile contact force `peak_force_n` over the history rows (sampled
//! at the history interval), and for a two-body scene (see
//! [`HertzPair`]) the first contact's duration `contact_time_s` (ends
//! interpolated linearly in the overlap) and largest overlap
//! `max_overlap_m`, tracked after every step; for a bar impact
//! ([`super::bar`]) `contact_time_s` and `rebound_speed_m_s`.

use super::bar::{BarImpact, BarMonitor};
use super::reference::{HertzPair, Measures};
use super::variant::Variant;
use crate::output::{prepare_output_dir, run as drive, write_atomic, RunError, RunPlan, RunRecord};
use crate::Simulation;
use serde::{Deserialize, Serialize};
use std::ops::ControlFlow;
use std::path::Path;

/// What one variant gave.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct VariantResult {
    /// Name and subdirectory (under `variants/`).
    pub name: String,
    /// The value of each varied key.
    pub values: Vec<f64>,
    /// `completed`, `aborted: …`, `refused: …` (e.g. dt above the limit)
    /// or `failed: …` (an output could not be written).
    pub status: String,
    /// The measures taken (see the module doc).
    pub measures: Measures,
    /// Signed relative error per measure against the reference.
    pub errors: Measures,
    /// Largest |relative error| (`None`: not measured, or the reference itself).
    pub error: Option<f64>,
    /// Wall time of the run \[s\] (the run driver's).
    pub wall_time_s: Option<f64>,
    /// Particles in the run.
    pub particles: Option<u64>,
    /// Particles × steps / wall time.
    pub particle_steps_per_s: Option<f64>,
    /// Steps taken.
    pub steps: Option<u64>,
    /// Time step \[s\].
    pub dt: Option<f64>,
    /// Threads the run used.
    pub threads: Option<u64>,
    /// The run's warnings.
    pub warnings: Vec<String>,
    /// On the Pareto front of error against wall time.
    pub on_front: bool,
}

impl VariantResult {
    /// A result with nothing measured (yet), status `pending`.
    pub fn empty_of(v: &Variant) -> Self {
        Self::empty(v, "pending".into())
    }

    fn empty(v: &Variant, status: String) -> Self {
        VariantResult {
            name: v.name.clone(),
            values: v.values.clone(),
            status,
            measures: Measures::new(),
            errors: Measures::new(),
            error: None,
            wall_time_s: None,
            particles: None,
            particle_steps_per_s: None,
            steps: None,
            dt: None,
            threads: None,
            warnings: Vec::new(),
            on_front: false,
        }
    }
}

/// Tracks the first contact of a two-body scene after every step.
#[derive(Debug, Default)]
struct ContactMonitor {
    prev: Option<(f64, f64)>,
    start: Option<f64>,
    end: Option<f64>,
    max_overlap: f64,
}

impl ContactMonitor {
    fn observe(&mut self, pair: &HertzPair, sim: &Simulation) {
        if self.end.is_some() {
            return;
        }
        let d = pair.overlap(&sim.positions(), &sim.radii());
        let t = sim.time();
        self.max_overlap = self.max_overlap.max(d);
        if let Some((t0, d0)) = self.prev {
            let cross = t0 + (t - t0) * d0 / (d0 - d);
            if d0 <= 0.0 && d > 0.0 && self.start.is_none() {
                self.start = Some(cross);
            } else if d0 > 0.0 && d <= 0.0 && self.start.is_some() {
                self.end = Some(cross);
            }
        }
        self.prev = Some((t, d));
    }

    fn measures(&self, out: &mut Measures) {
        if let (Some(a), Some(b)) = (self.start, self.end) {
            out.insert("contact_time_s".into(), b - a);
        }
        if self.start.is_some() {
            out.insert("max_overlap_m".into(), self.max_overlap);
        }
    }
}

/// The depth measures of a summary's `penetration` table (see the module doc).
fn depth_measures(p: &serde_json::Value, out: &mut Measures) {
    let ricochet = p["outcome"].as_str() == Some("ricochet");
    for k in ["horizontal_m", "vertical_m", "normal_m", "max_normal_m"] {
        let from = match k {
            "horizontal_m" if ricochet => "max_horizontal_m",
            "normal_m" if ricochet => "max_normal_m",
            _ => k,
        };
        if let Some(x) = p[from].as_f64() {
            out.insert(k.into(), x);
        }
    }
}

fn summary_measures(record: &RunRecord, out: &mut Measures) {
    depth_measures(&record.summary["penetration"], out);
    let h = &record.history;
    if let (Some(fx), Some(fy), Some(fz)) = (
        h.column("projectile_fx"),
        h.column("projectile_fy"),
        h.column("projectile_fz"),
    ) {
        let peak = (0..fx.len())
            .map(|i| (fx[i] * fx[i] + fy[i] * fy[i] + fz[i] * fz[i]).sqrt())
            .fold(0.0, f64::max);
        out.insert("peak_force_n".into(), peak);
    }
}

fn costs(record: &RunRecord, r: &mut VariantResult) {
    let run = &record.summary["run"];
    r.wall_time_s = run["wall_time_s"].as_f64();
    r.particles = run["particles"].as_u64();
    r.particle_steps_per_s = run["particle_steps_per_s"].as_f64();
    r.steps = run["steps"].as_u64();
    r.dt = run["dt"].as_f64();
    r.threads = run["threads"].as_u64();
    r.warnings = record.summary["warnings"]
        .as_array()
        .map(|a| {
            a.iter()
                .filter_map(|w| w.as_str().map(String::from))
                .collect()
        })
        .unwrap_or_default();
}

/// What a run tracks after every step (each `None`: not tracked).
#[derive(Debug, Clone, Copy, Default)]
pub struct Tracked<'a> {
    /// A two-body Hertz impact.
    pub pair: Option<&'a HertzPair>,
    /// A bar striking a wall.
    pub bar: Option<&'a BarImpact>,
}

/// Runs `variant` on `threads` threads into `dir` (a run output directory;
/// its `scene.toml` is the variant's scene). `base_dir` resolves the
/// scene's relative paths; `track` turns on the contact monitors.
pub fn run_variant(
    variant: &Variant,
    base_dir: &Path,
    dir: &Path,
    threads: usize,
    track: Tracked<'_>,
) -> VariantResult {
    let (pair, bar) = (track.pair, track.bar);
    if let Err(e) = prepare_output_dir(dir) {
        return VariantResult::empty(variant, format!("failed: {e}"));
    }
    let scene_file = dir.join("scene.toml");
    if let Err(e) = write_atomic(&scene_file, variant.text.as_bytes()) {
        let msg = format!("failed: cannot write {}: {e}", scene_file.display());
        return VariantResult::empty(variant, msg);
    }
    let mut scene = variant.scene.clone();
    scene.simulation.threads = threads;
    let mut sim = match Simulation::new(&scene, base_dir) {
        Ok(s) => s,
        Err(e) => return VariantResult::empty(variant, format!("refused: {e}")),
    };
    let mut plan = RunPlan::new(&scene, &sim, Some(dir.to_path_buf()));
    let mut monitor = ContactMonitor::default();
    let mut bar_monitor = BarMonitor::default();
    if pair.is_some() || bar.is_some() {
        // A callback after every step, so the contact is tracked step by step.
        plan.callback_every_s = 0.0;
    }
    if let Some(p) = pair {
        monitor.observe(p, &sim);
    }
    let result = drive(&mut sim, &plan, |s| {
        if let Some(p) = pair {
            monitor.observe(p, s);
        }
        if let Some(b) = bar {
            bar_monitor.observe(b, s);
        }
        ControlFlow::Continue(())
    });
    let (record, status) = match result {
        Ok(r) => (r, "completed".to_string()),
        Err(RunError::Engine { error, record }) => (*record, format!("aborted: {error}")),
        Err(RunError::Output(e)) => return VariantResult::empty(variant, format!("failed: {e}")),
        Err(RunError::Checkpoint(e)) => {
            return VariantResult::empty(variant, format!("failed: {e}"))
        }
    };
    let mut r = VariantResult::empty(variant, status);
    summary_measures(&record, &mut r.measures);
    monitor.measures(&mut r.measures);
    bar_monitor.measures(&mut r.measures);
    costs(&record, &mut r);
    r
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_ricochet_is_measured_by_its_largest_depths() {
        let p = serde_json::json!({
            "outcome": "ricochet", "horizontal_m": -0.01, "max_horizontal_m": 0.013,
            "normal_m": 0.0, "max_normal_m": 0.0132, "vertical_m": 0.07,
        });
        let mut m = Measures::new();
        depth_measures(&p, &mut m);
        assert_eq!(m["horizontal_m"], 0.013);
        assert_eq!(m["normal_m"], 0.0132);
        assert_eq!(m["vertical_m"], 0.07);
        let p = serde_json::json!({
            "outcome": "penetration", "horizontal_m": 0.2, "max_horizontal_m": 0.21,
            "normal_m": 0.19, "max_normal_m": 0.2, "vertical_m": 0.01,
        });
        let mut m = Measures::new();
        depth_measures(&p, &mut m);
        assert_eq!((m["horizontal_m"], m["normal_m"]), (0.2, 0.19));
    }
}
