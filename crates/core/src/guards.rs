//! Stability guards: each monitored quantity has a warning and an abort level.
//!
//! | quantity | warning | abort |
//! |---|---|---|
//! | overlap / smaller radius | `guards.overlap_warn` | `guards.overlap_abort` |
//! | displacement in one step | half the skin (the neighbour list may go stale within the step) | the particle's radius (it can tunnel through a neighbour) |
//! | non-finite position or velocity | — | always |
//! | leaving `guards.domain` | each particle (it is removed from the run) | more than half of the particles gone |
//! | energy growth without input: `−balance / scale` | `guards.energy_growth_warn` | `guards.energy_growth_abort` |
//!
//! The energy scale is `max(E₀, |W_gravity| + dissipated, stored)`; the
//! balance books gravity work as input, so grains falling from rest do not
//! count as growth (`tests/energy_growth_guard.rs`). Warnings
//! are deduplicated per quantity: the first is kept, later ones are counted.
//! An abort is a [`StabilityError`] naming the quantity, the particle (input
//! index), the step and the time; the simulation keeps the state of that step.

use crate::error::StabilityError;
use crate::scene::GuardSpec;

/// Guard levels and the warnings recorded so far.
#[derive(Debug, Clone)]
pub struct Guards {
    /// Levels from the scene.
    pub spec: GuardSpec,
    warnings: Vec<String>,
    seen: Vec<(String, String, u64)>,
}

/// Where and when a guard looks.
#[derive(Debug, Clone, Copy)]
pub struct At {
    /// Step count.
    pub step: u64,
    /// Time \[s\].
    pub time: f64,
}

fn abort(
    quantity: &str,
    particle: Option<usize>,
    at: At,
    value: f64,
    limit: f64,
    advice: &str,
) -> StabilityError {
    let who = particle.map_or(String::new(), |p| format!(" of particle {p}"));
    StabilityError {
        quantity: quantity.to_string(),
        particle,
        step: at.step,
        time: at.time,
        value,
        limit,
        message: format!(
            "{quantity}{who} is {value:.4e} at step {} (t = {:.6e} s), above the abort level {limit:.4e}; {advice}",
            at.step, at.time
        ),
    }
}

impl Guards {
    /// Guards with the scene's levels.
    pub fn new(spec: GuardSpec) -> Self {
        Self {
            spec,
            warnings: Vec::new(),
            seen: Vec::new(),
        }
    }

    /// Deduplicated warnings, each naming quantity, particle, step and time.
    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }

    /// Records a warning found outside the step's guards (e.g. at assembly).
    pub fn note(&mut self, quantity: &'static str, message: String) {
        self.warn(quantity, message);
    }

    fn warn(&mut self, quantity: &'static str, message: String) {
        if let Some(k) = self.seen.iter().position(|s| s.0 == quantity) {
            self.seen[k].2 += 1;
            self.warnings[k] = format!("{} (and {} more times)", self.seen[k].1, self.seen[k].2);
        } else {
            self.seen.push((quantity.to_string(), message.clone(), 0));
            self.warnings.push(message);
        }
    }

    /// Largest overlap / smaller radius of this step.
    pub fn overlap(&mut self, ratio: f64, particle: usize, at: At) -> Result<(), StabilityError> {
        const Q: &str = "overlap/radius";
        if ratio > self.spec.overlap_abort {
            return Err(abort(
                Q,
                Some(particle),
                at,
                ratio,
                self.spec.overlap_abort,
                "the contacts are too soft for the load or the time step too large",
            ));
        }
        if ratio > self.spec.overlap_warn {
            self.warn(
                Q,
                format!(
                    "warning: overlap/radius of particle {particle} reached {ratio:.4} (warning level {}) at step {} (t = {:.6e} s): beyond small strain, where Hertz contact theory (overlap much smaller than the radius) is not valid; the contact forces there are outside the model's validity",
                    self.spec.overlap_warn, at.step, at.time
                ),
            );
        }
        Ok(())
    }

    /// Largest displacement of this step against half the skin and the radius.
    pub fn step_displacement(
        &mut self,
        disp: f64,
        skin: f64,
        radius: f64,
        particle: usize,
        at: At,
    ) -> Result<(), StabilityError> {
        const Q: &str = "displacement per step";
        if disp > radius {
            return Err(abort(
                Q,
                Some(particle),
                at,
                disp,
                radius,
                "the particle can pass through its neighbours; reduce dt",
            ));
        }
        if disp > 0.5 * skin {
            self.warn(
                Q,
                format!(
                    "warning: skin violation: particle {particle} moved {disp:.4e} m in one step, more than half the skin ({:.4e} m), at step {} (t = {:.6e} s); reduce dt or enlarge simulation.skin",
                    0.5 * skin, at.step, at.time
                ),
            );
        }
        Ok(())
    }

    /// A non-finite position or velocity: always an abort.
    pub fn non_finite(&self, what: &str, particle: usize, at: At) -> StabilityError {
        let mut e = abort("non-finite state", Some(particle), at, f64::NAN, 0.0, "");
        e.message = format!(
            "non-finite {what} of particle {particle} at step {} (t = {:.6e} s); the run is unstable (reduce dt)",
            at.step, at.time
        );
        e
    }

    /// A particle left the domain and was removed; aborts once more than half are gone.
    pub fn left_domain(
        &mut self,
        particle: usize,
        removed: usize,
        total: usize,
        at: At,
    ) -> Result<(), StabilityError> {
        const Q: &str = "leaving the domain";
        self.warn(
            Q,
            format!(
                "warning: particle {particle} left the domain at step {} (t = {:.6e} s) and was removed from the run",
                at.step, at.time
            ),
        );
        if 2 * removed > total {
            let mut e = abort(
                "particles out of the domain",
                Some(particle),
                at,
                removed as f64,
                total as f64 / 2.0,
                "check the domain, the walls and the time step",
            );
            e.message = format!(
                "{removed} of {total} particles have left the domain (last: particle {particle}) by step {} (t = {:.6e} s); check the domain, the walls and the time step",
                at.step, at.time
            );
            return Err(e);
        }
        Ok(())
    }

    /// A particle that moved more than its radius relative to the FE
    /// surface in one step: it may have passed through it (a warning).
    pub fn tunnelling(&mut self, particle: usize, displacement: f64, radius: f64, at: At) {
        const Q: &str = "FE surface tunnelling";
        self.warn(
            Q,
            format!(
                "warning: particle {particle} moved {displacement:.4e} m relative to the FE projectile surface at step {} (t = {:.6e} s), more than its radius {radius:.4e} m: it may pass through the surface; reduce dt",
                at.step, at.time
            ),
        );
    }

    /// The rigid projectile's surface reached wall `wall` (a `[[walls]]`
    /// index) by `depth`: it passes through walls (no projectile–wall
    /// contact is modelled), a warning.
    pub fn projectile_through_wall(&mut self, wall: usize, depth: f64, at: At) {
        const Q: &str = "projectile reaches a wall";
        self.warn(
            Q,
            format!(
                "warning: the rigid projectile reached walls[{wall}] ({depth:.3e} m into its plane; wall faces are unbounded, a box's sides extend above an open top) at step {} (t = {:.6e} s); a rigid projectile does not contact walls and passes through them, so what follows is not a wall impact (use kind = \"deformable\" for a projectile against walls, or a larger container)",
                at.step, at.time
            ),
        );
    }

    /// Hourglass work over stress work of a deformable projectile: above
    /// 10 % the one-point elements' hourglass control carries too much of
    /// the deformation (REFERENCES.md §4), a warning.
    pub fn hourglass_share(&mut self, share: f64, at: At) {
        const Q: &str = "FE hourglass energy";
        if share > 0.1 {
            self.warn(
                Q,
                format!(
                    "warning: FE hourglass energy is {:.1} % of the internal energy (warning level 10 %) at step {} (t = {:.6e} s); refine the mesh or lower `hourglass`",
                    100.0 * share,
                    at.step,
                    at.time
                ),
            );
        }
    }

    /// Relative energy growth without input (`−balance / scale`).
    pub fn energy_growth(&mut self, growth: f64, at: At) -> Result<(), StabilityError> {
        const Q: &str = "energy growth";
        if growth > self.spec.energy_growth_abort {
            return Err(abort(
                Q,
                None,
                at,
                growth,
                self.spec.energy_growth_abort,
                "energy is being created: the time step is too large for the contacts",
            ));
        }
        if growth > self.spec.energy_growth_warn {
            self.warn(
                Q,
                format!(
                    "warning: energy grew by {growth:.4e} of its scale without input (warning level {}) at step {} (t = {:.6e} s)",
                    self.spec.energy_growth_warn, at.step, at.time
                ),
            );
        }
        Ok(())
    }
}

impl crate::checkpoint::Checkpointable for Guards {
    fn save_state(&self, e: &mut crate::checkpoint::Encoder) {
        e.len(self.seen.len());
        for ((quantity, first, more), shown) in self.seen.iter().zip(&self.warnings) {
            e.str(quantity);
            e.str(first);
            e.u64(*more);
            e.str(shown);
        }
    }

    fn restore_state(
        &mut self,
        d: &mut crate::checkpoint::Decoder,
    ) -> Result<(), crate::checkpoint::CheckpointError> {
        let n = d.len(32)?;
        self.seen.clear();
        self.warnings.clear();
        for _ in 0..n {
            let (quantity, first, more) = (d.str()?, d.str()?, d.u64()?);
            self.seen.push((quantity, first, more));
            self.warnings.push(d.str()?);
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hourglass_share_warns_above_ten_percent() {
        let mut g = Guards::new(GuardSpec::default());
        let at = At {
            step: 3,
            time: 1e-6,
        };
        g.hourglass_share(0.09, at);
        assert!(g.warnings().is_empty());
        g.hourglass_share(0.11, at);
        assert!(g.warnings()[0].contains("11.0 %"), "{:?}", g.warnings());
    }

    #[test]
    fn warnings_are_deduplicated_and_counted() {
        let mut g = Guards::new(GuardSpec::default());
        let at = At {
            step: 3,
            time: 1e-3,
        };
        g.overlap(0.1, 7, at).unwrap();
        g.overlap(0.2, 8, at).unwrap();
        assert_eq!(g.warnings().len(), 1);
        assert!(g.warnings()[0].contains("particle 7") && g.warnings()[0].contains("1 more"));
        let e = g.overlap(0.5, 9, at).unwrap_err();
        assert_eq!(e.particle, Some(9));
        assert!(e.message.contains("step 3"), "{}", e.message);
    }

    #[test]
    fn non_finite_is_an_abort_naming_particle_and_step() {
        let g = Guards::new(GuardSpec::default());
        let e = g.non_finite(
            "position",
            4,
            At {
                step: 10,
                time: 2.0,
            },
        );
        assert!(e.message.contains("particle 4") && e.message.contains("step 10"));
    }
}
