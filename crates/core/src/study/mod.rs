//! Studies: a scene run over a grid of settings, each variant's error
//! against a reference set against what it cost, and the Pareto front of
//! the two.
//!
//! [`StudyPlan::new`] parses the grid ([`grid`]), builds and validates every
//! variant before anything runs ([`variant`]), and resolves the reference
//! ([`reference`]); [`StudyPlan::run`] runs the variants through the run
//! driver, `jobs` at a time with `cores / jobs` threads each (so the jobs
//! do not oversubscribe the cores), each into `variants/<name>/` of the
//! study directory ([`run`]); [`StudyPlan::finish`] computes the errors, the
//! front and the best setting within a time budget ([`pareto`]), and
//! [`StudyReport::write`] writes `study.csv` and `study.json` ([`report`]).

pub mod bar;
pub mod grid;
pub mod pareto;
pub mod reference;
pub mod report;
pub mod run;
pub mod stability;
pub mod variant;

pub use bar::BarImpact;
pub use grid::Vary;
pub use reference::{HertzPair, Measures, Reference};
pub use report::{prepare_study_dir, StudyReport, STUDY_MARKER};
pub use run::VariantResult;
pub use variant::{BaseScene, Variant};

use crate::output::OutputError;
use crate::scene::SceneError;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

/// What can be wrong with a study before or while it runs.
#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    /// A `--vary` argument is malformed (empty list, not a number, ...).
    #[error("--vary {arg}: {message}")]
    Vary {
        /// The argument (or key) concerned.
        arg: String,
        /// What is wrong and what would be valid.
        message: String,
    },
    /// A varied key is not a numeric key of the scene.
    #[error("--vary: `{key}` is not a numeric key of the scene; close valid keys: {}", close.join(", "))]
    UnknownKey {
        /// The key given.
        key: String,
        /// The closest valid keys.
        close: Vec<String>,
    },
    /// The base scene is invalid.
    #[error(transparent)]
    BaseScene(#[from] SceneError),
    /// A variant's scene is invalid (a value out of range).
    #[error("variant {variant}: {message}")]
    Scene {
        /// The variant and its values.
        variant: String,
        /// The scene error.
        message: String,
    },
    /// The reference does not exist or does not fit the scene.
    #[error("{0}")]
    Reference(String),
    /// A file could not be read.
    #[error("cannot read {path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's reason.
        source: std::io::Error,
    },
    /// The study directory cannot be used or written.
    #[error(transparent)]
    Output(#[from] OutputError),
}

/// A study ready to run: every variant built and validated.
#[derive(Debug, Clone)]
pub struct StudyPlan {
    /// The scene varied.
    pub base: BaseScene,
    /// The varied keys.
    pub vary: Vec<Vary>,
    /// The variants, in grid order.
    pub variants: Vec<Variant>,
    /// What they are compared with.
    pub reference: Reference,
    /// The two-body pair tracked after every step, where the scene is one.
    pub pair: Option<HertzPair>,
    /// The bar impact tracked after every step, where the scene is one.
    pub bar: Option<BarImpact>,
    /// The directory the scene's relative paths start from.
    pub base_dir: PathBuf,
}

impl StudyPlan {
    /// Builds the plan of `scene` over `vary` against `reference` (see
    /// [`Reference::resolve`]); nothing runs and nothing is written.
    pub fn new(scene: &Path, vary: Vec<Vary>, reference: Option<&str>) -> Result<Self, StudyError> {
        let base = BaseScene::load(scene)?;
        for v in &vary {
            base.check_key(&v.key)?;
        }
        let grid = grid::combinations(&vary)?;
        let variants = grid
            .iter()
            .enumerate()
            .map(|(i, values)| base.variant(&format!("v{i:03}"), &vary, values))
            .collect::<Result<Vec<_>, _>>()?;
        let reference = Reference::resolve(reference, &base.scene)?;
        let pair = match &reference {
            Reference::Hertz(p) => Some(p.clone()),
            Reference::Scene { .. } | Reference::Bar(_) => None,
            Reference::Finest => HertzPair::of_scene(&base.scene).ok(),
        };
        let bar = match &reference {
            Reference::Bar(b) => Some(b.clone()),
            Reference::Finest => BarImpact::of_scene(&base.scene).ok(),
            _ => None,
        };
        let base_dir = scene.parent().map(Path::to_path_buf).unwrap_or_default();
        Ok(StudyPlan {
            base,
            vary,
            variants,
            reference,
            pair,
            bar,
            base_dir,
        })
    }

    /// Runs variant `i` on `threads` threads into `out/variants/<name>`.
    pub fn run_one(&self, i: usize, out: &Path, threads: usize) -> VariantResult {
        let v = &self.variants[i];
        let dir = out.join("variants").join(&v.name);
        let track = run::Tracked {
            pair: self.pair.as_ref(),
            bar: self.bar.as_ref(),
        };
        run::run_variant(v, &self.base_dir, &dir, threads, track)
    }

    /// `(jobs, threads per job)` for `jobs` requested on this machine: at
    /// most one job per core and per variant, `cores / jobs` threads each.
    pub fn threads_per_job(&self, jobs: usize) -> (usize, usize) {
        let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
        let jobs = jobs.clamp(1, cores.min(self.variants.len()).max(1));
        (jobs, (cores / jobs).max(1))
    }

    /// Runs every variant into `out` (refused if it holds someone else's
    /// files), `jobs` at a time; `progress` is called as each one ends.
    /// Returns the finished report (not yet written: see [`StudyReport::write`]).
    pub fn run(
        &self,
        out: &Path,
        jobs: usize,
        budget_s: Option<f64>,
        progress: impl Fn(&VariantResult) + Sync,
    ) -> Result<StudyReport, StudyError> {
        prepare_study_dir(out)?;
        let (jobs, threads) = self.threads_per_job(jobs);
        let next = AtomicUsize::new(0);
        let results: Mutex<Vec<Option<VariantResult>>> =
            Mutex::new(vec![None; self.variants.len()]);
        std::thread::scope(|s| {
            for _ in 0..jobs {
                s.spawn(|| loop {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    if i >= self.variants.len() {
                        break;
                    }
                    let r = self.run_one(i, out, threads);
                    progress(&r);
                    if let Ok(mut all) = results.lock() {
                        all[i] = Some(r);
                    }
                });
            }
        });
        let results: Vec<VariantResult> = results
            .into_inner()
            .unwrap_or_default()
            .into_iter()
            .zip(&self.variants)
            .map(|(r, v)| {
                r.unwrap_or_else(|| VariantResult {
                    status: "failed: the job running it panicked".into(),
                    ..run::VariantResult::empty_of(v)
                })
            })
            .collect();
        let mut report = self.finish(results, budget_s);
        report.jobs = jobs;
        report.threads_per_job = threads;
        Ok(report)
    }

    /// Index of the finest variant: the smallest value of every key.
    pub fn finest(&self) -> Option<usize> {
        let mins: Vec<f64> = self
            .vary
            .iter()
            .map(|v| v.values.iter().copied().fold(f64::INFINITY, f64::min))
            .collect();
        self.variants.iter().position(|v| v.values == mins)
    }

    /// Errors against the reference, the Pareto front and the best setting
    /// within `budget_s`, from the results of every variant (in grid order).
    pub fn finish(&self, mut results: Vec<VariantResult>, budget_s: Option<f64>) -> StudyReport {
        let finest = self.finest();
        let (values, reference_variant) = match self.reference.values() {
            Some(v) => (Some(v), None),
            None => match finest {
                Some(i) if results[i].status == "completed" => {
                    (Some(results[i].measures.clone()), Some(i))
                }
                _ => (None, finest),
            },
        };
        for (i, r) in results.iter_mut().enumerate() {
            if let (Some(v), true) = (&values, Some(i) != reference_variant) {
                let (e, worst) = reference::errors(&r.measures, v);
                r.errors = e;
                r.error = worst;
            }
        }
        let points: Vec<(Option<f64>, Option<f64>)> =
            results.iter().map(|r| (r.wall_time_s, r.error)).collect();
        let front = pareto::front(&points);
        for &i in &front {
            results[i].on_front = true;
        }
        let best = budget_s.and_then(|b| pareto::best_within(&points, b));
        StudyReport {
            scene: self.base.path.clone(),
            keys: self.vary.iter().map(|v| v.key.clone()).collect(),
            reference: self.reference.describe(),
            reference_values: values,
            reference_variant: reference_variant.map(|i| self.variants[i].name.clone()),
            estimate: self.reference.is_estimate(),
            front: front.iter().map(|&i| results[i].name.clone()).collect(),
            budget_s,
            best: best.map(|i| results[i].name.clone()),
            variants: results,
            jobs: 1,
            threads_per_job: 1,
        }
    }
}
