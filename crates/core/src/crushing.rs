//! Grain crushing: a grain loaded past its strength becomes a smaller grain
//! of the same mass.
//!
//! Sand struck at 100–200 m/s crushes at the projectile's nose: contact
//! stresses reach hundreds of MPa while quartz grains fail at a few tens
//! (docs/koyanagi.md). Elastic, unbreakable spheres cannot do this and jam
//! into a solid-like network ahead of the projectile. This module is the
//! simplest model that lets the comminuted material compact and flow.
//!
//! **Criterion.** After the forces of a step, a grain of diameter `d` of a
//! `[[crushing]]` material crushes when its largest contact force (with
//! another grain or with the rigid projectile; magnitude, normal and
//! tangential together) exceeds `σ_c d²`: `F/d²` is the characteristic
//! stress of a single-particle crushing test (Jaeger 1967; McDowell & Bolton
//! 1998), so `σ_c` is that test's strength. The rule is the same at any
//! `radius_scale`: coarse grains under the same bulk stress carry contact
//! forces `∝ d²`, so the bulk stress at which crushing starts does not
//! depend on the resolution. No Weibull scatter or size effect.
//!
//! **Replacement.** The grain keeps its mass, position, velocity and spin;
//! its radius becomes `radius_ratio` × the old one (its moment of inertia
//! follows, `I = 2/5 m r²`). It stands for its largest fragment with the
//! fines lumped into it: the fines fill the pores, and the volume the grain
//! gives up is what lets the bulk compact. A grain crushes again while its
//! new radius stays at or above `min_radius_ratio` × the smallest initial
//! radius of its material (the finest fragment represented). Walls and a
//! deformable projectile do not trigger crushing (the scene refuses the
//! latter).
//!
//! **Conservation and books.** Mass and linear momentum are kept exactly.
//! The stored spring energy of the crushed grains' contacts is released (the
//! overlaps shrink or open) and booked as `crushing` dissipation, evaluated
//! exactly before and after the change from the same histories
//! ([`crate::contact::kernel::ContactClass::marked_contacts`]); the spin's
//! kinetic energy lost with the smaller moment of inertia (ω is kept, so
//! the grain's spin angular momentum falls by `1 − ratio²`) is booked there
//! too. The energy balance therefore still measures integration error only.
//!
//! **Time step.** A crushed grain is denser for its size: its Rayleigh time
//! grows as `r^-1/2` at fixed mass and its Hertz contact times grow, so the
//! step chosen for the initial grains stays stable.
//!
//! **Fragments (`fragments = "split"`).** Instead, the grain of radius `r`
//! and mass `m` becomes two fragments of radius `r_f = 2^(-1/3) r` and mass
//! `m/2` (together its volume: its density), centred at `x ± (r − r_f) e`
//! with `e` the direction of its largest contact force (the loading axis;
//! [`axis`]). Each lies inside the parent's sphere, so no neighbour overlaps
//! a fragment more than it overlapped the parent: the change releases
//! stored energy and never creates it, booked as above. Each fragment takes
//! the parent's rigid-body velocity at its centre, `v ± ω × (r − r_f) e`,
//! and its spin: mass and linear momentum are kept, the kinetic energy
//! changes by `m |ω × (r − r_f) e|² / 2` minus the spin energy the smaller
//! moments of inertia lose (booked in `crushing`; angular momentum about
//! the parent's centre is not kept exactly). The siblings overlap each
//! other by `1.17 r` and do not interact until they have been apart once
//! ([`siblings`]). The first fragment keeps the grain's slot, id and
//! contact histories; the second is appended with the next id, and the
//! neighbour lists are rebuilt after a step that split grains. A fragment
//! splits again while its own fragments stay at or above the floor. Unlike
//! a lumped grain a fragment is not denser, only smaller, so its contact
//! and Rayleigh times are shorter: the automatic step is sized for the
//! smallest fragment the floor allows
//! ([`Crushing::with_smallest_fragments`]). The descendants of a grain all
//! lie inside its first sphere and fill its volume, so they overlap one
//! another until the bulk pushes them apart (docs/koyanagi.md, "Fragments
//! as particles"). Checkpoints of such runs are refused (the particle count
//! grows).

use crate::contact::V3;
use crate::materials::MaterialTable;
use crate::particles::ParticleStore;
use crate::scene::{CrushingSpec, FragmentModel};

pub mod axis;
pub mod siblings;

use siblings::Siblings;

/// Fragment radius over the grain's with `fragments = "split"`: 2^(-1/3),
/// two fragments of the grain's volume.
pub const FRAGMENT_RATIO: f64 = 0.7937005259840998;

/// The rule of one crushable material.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Rule {
    /// σ_c \[Pa\].
    strength: f64,
    /// New radius / old radius.
    ratio: f64,
    /// Smallest radius a crushed grain may take \[m\].
    floor: f64,
    /// Two fragments (`"split"`) rather than one denser grain.
    split: bool,
}

/// The crushing rules of a scene and what they did.
#[derive(Debug, Clone, PartialEq)]
pub struct Crushing {
    /// Per material index: its rule, if it crushes.
    rules: Vec<Option<Rule>>,
    /// Crush events so far.
    events: u64,
    /// Largest contact force per particle of the current step (scratch).
    f_max: Vec<f64>,
    /// Sibling fragments that may not interact yet (`"split"` only).
    siblings: Siblings,
}

impl Crushing {
    /// The rules of `specs` (names checked by the scene), with each floor
    /// taken from the smallest radius of the material among `particles`
    /// (the run's initial grains). `None` without rules.
    pub fn new(
        specs: &[CrushingSpec],
        table: &MaterialTable,
        particles: &ParticleStore,
    ) -> Option<Self> {
        if specs.is_empty() {
            return None;
        }
        let mut rules = vec![None; table.materials.len()];
        for s in specs {
            let Some(m) = table.index(&s.material) else {
                continue;
            };
            let r_min = (0..particles.len())
                .filter(|&k| particles.material[k] as usize == m)
                .map(|k| particles.radius[k])
                .fold(f64::INFINITY, f64::min);
            let split = s.fragments == FragmentModel::Split;
            rules[m] = Some(Rule {
                strength: s.strength,
                ratio: if split {
                    FRAGMENT_RATIO
                } else {
                    s.lump_ratio()
                },
                floor: s.min_radius_ratio * r_min,
                split,
            });
        }
        Some(Self {
            rules,
            events: 0,
            f_max: Vec::new(),
            siblings: Siblings::default(),
        })
    }

    /// Whether some rule splits grains into fragments (`"split"`).
    pub fn splits(&self) -> bool {
        self.rules.iter().flatten().any(|r| r.split)
    }

    /// Per material whose grains split: `(material index, floor radius
    /// \[m\])`. No fragment is smaller than its material's floor, and a
    /// fragment has its material's density.
    pub fn smallest_fragments(&self) -> Vec<(usize, f64)> {
        self.rules
            .iter()
            .enumerate()
            .filter_map(|(m, r)| r.filter(|r| r.split).map(|r| (m, r.floor)))
            .collect()
    }

    /// `particles` with, per material whose grains split, one more grain
    /// at rest of the floor radius and the material's density (the
    /// smallest fragment the rule allows) at the place of its first grain,
    /// for the time step to be sized on, and a line saying so; `None`
    /// without a `"split"` rule.
    pub fn with_smallest_fragments(
        &self,
        particles: &ParticleStore,
        table: &MaterialTable,
    ) -> Option<(ParticleStore, String)> {
        let fragments = self.smallest_fragments();
        if fragments.is_empty() {
            return None;
        }
        let mut p = particles.clone();
        let mut what = Vec::new();
        for (m, r) in fragments {
            let Some(k) = (0..particles.len()).find(|&k| particles.material[k] as usize == m)
            else {
                continue;
            };
            let x = particles.position[k];
            let mat = &table.materials[m];
            p.push(
                [x.x, x.y, x.z],
                [0.0; 3],
                [0.0; 3],
                r,
                mat.density,
                m as u32,
            );
            what.push(format!("{} fragments down to R = {r:.3e} m", mat.name));
        }
        if what.is_empty() {
            return None;
        }
        let why = format!(
            "sized for the smallest crushing fragments ({})",
            what.join(", ")
        );
        Some((p, why))
    }

    /// The sibling fragments that may not interact yet.
    pub fn siblings(&self) -> &Siblings {
        &self.siblings
    }

    /// The sibling pairs, mutable (re-indexing after a sort, release).
    pub fn siblings_mut(&mut self) -> &mut Siblings {
        &mut self.siblings
    }

    /// Crush events so far.
    pub fn events(&self) -> u64 {
        self.events
    }

    /// Sets the event count (checkpoint restore).
    pub fn set_events(&mut self, events: u64) {
        self.events = events;
    }

    /// A zeroed buffer of `n` per-particle largest contact forces, to be
    /// filled by the contact classes and handed to [`Self::select`].
    pub fn take_force_buffer(&mut self, n: usize) -> Vec<f64> {
        let mut f = std::mem::take(&mut self.f_max);
        f.clear();
        f.resize(n, 0.0);
        f
    }

    /// The active grains (ascending internal index) whose largest contact
    /// force `f_max` exceeds their crushing force and which may still
    /// shrink; the buffer is kept for the next step.
    pub fn select(&mut self, p: &ParticleStore, f_max: Vec<f64>) -> Vec<usize> {
        let picked = (0..p.len())
            .filter(|&i| {
                let Some(rule) = self.rules[p.material[i] as usize] else {
                    return false;
                };
                let d = 2.0 * p.radius[i];
                p.active[i]
                    && f_max[i] > rule.strength * d * d
                    && p.radius[i] * rule.ratio >= rule.floor
            })
            .collect();
        self.f_max = f_max;
        picked
    }

    /// Shrinks the `picked` grains (mass, velocity, spin kept); returns the
    /// rotational kinetic energy lost with their moments of inertia \[J\].
    pub fn shrink(&mut self, p: &mut ParticleStore, picked: &[usize]) -> f64 {
        let mut lost = 0.0;
        for &i in picked {
            let Some(rule) = self.rules[p.material[i] as usize] else {
                continue;
            };
            let inertia = 1.0 / p.inv_inertia[i];
            let new_inertia = p.set_radius(i, p.radius[i] * rule.ratio);
            lost += 0.5 * (inertia - new_inertia) * p.angular_velocity[i].norm_squared();
            self.events += 1;
        }
        lost
    }

    /// Crushes the `picked` grains (ascending internal index), splitting
    /// those of a `"split"` rule along the unit loading axis `axes[k]` of
    /// `picked[k]` (fragments appended in that order, sibling pairs
    /// recorded) and shrinking the others; returns the kinetic energy the
    /// change released \[J\] (booked as crushing; negative if it added).
    pub fn apply(&mut self, p: &mut ParticleStore, picked: &[usize], axes: &[V3]) -> f64 {
        let mut lost = 0.0;
        for (&i, e) in picked.iter().zip(axes) {
            let Some(rule) = self.rules[p.material[i] as usize] else {
                continue;
            };
            if !rule.split {
                lost += self.shrink(p, &[i]);
                continue;
            }
            let r = p.radius[i];
            let r_f = r * FRAGMENT_RATIO;
            let before = kinetic_energy(p, i);
            let j = p.split(i, r_f, (r - r_f) * e);
            lost += before - kinetic_energy(p, i) - kinetic_energy(p, j);
            self.siblings.add_split(p, i, j);
            self.events += 1;
        }
        lost
    }
}

/// Translational and rotational kinetic energy of particle `i` \[J\].
fn kinetic_energy(p: &ParticleStore, i: usize) -> f64 {
    0.5 * p.mass[i] * p.velocity[i].norm_squared()
        + 0.5 * p.angular_velocity[i].norm_squared() / p.inv_inertia[i]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn store(radii: &[f64]) -> ParticleStore {
        let mut p = ParticleStore::default();
        for (k, &r) in radii.iter().enumerate() {
            p.push(
                [k as f64, 0.0, 0.0],
                [1.0, 0.0, 0.0],
                [0.0, 0.0, 10.0],
                r,
                2650.0,
                0,
            );
        }
        p
    }

    fn rule(floor: f64) -> Crushing {
        Crushing {
            rules: vec![Some(Rule {
                strength: 1e7,
                ratio: 0.5,
                floor,
                split: false,
            })],
            events: 0,
            f_max: Vec::new(),
            siblings: Siblings::default(),
        }
    }

    #[test]
    fn crushes_above_sigma_d_squared_and_down_to_the_floor() {
        let p = store(&[1e-3, 1e-3, 1e-3]);
        let mut c = rule(0.5e-3);
        // σ_c d² = 1e7 · 4e-6 = 40 N.
        assert_eq!(c.select(&p, vec![39.9, 40.1, 1e3]), vec![1, 2]);
        let small = store(&[0.9e-3]);
        assert!(
            c.select(&small, vec![1e3]).is_empty(),
            "0.45 mm is below the 0.5 mm floor"
        );
    }

    fn split_rule() -> Crushing {
        let mut c = rule(0.0);
        c.rules[0] = c.rules[0].map(|r| Rule {
            ratio: FRAGMENT_RATIO,
            split: true,
            ..r
        });
        c
    }

    #[test]
    fn a_split_keeps_mass_momentum_and_volume_inside_the_parent_sphere() {
        let mut p = store(&[2e-3, 1e-3]);
        p.angular_velocity[0] = V3::new(3.0, -7.0, 40.0);
        let (x, v, w, r, m) = (
            p.position[0],
            p.velocity[0],
            p.angular_velocity[0],
            p.radius[0],
            p.mass[0],
        );
        let e = V3::new(1.0, 2.0, -2.0) / 3.0;
        let ke0 = kinetic_energy(&p, 0) + kinetic_energy(&p, 1);
        let mut c = split_rule();
        c.siblings.reindex(&p.id);
        let lost = c.apply(&mut p, &[0], &[e]);
        assert_eq!((p.len(), c.events()), (3, 1));
        assert_eq!(p.id, vec![0, 1, 2], "the second fragment takes the next id");
        // Halving is exact in binary; the momentum sum is one rounding of
        // v ± ω × offset (|v| = 1 m/s: 1e-15 is a few ulps).
        assert_eq!(p.mass[0] + p.mass[2], m);
        let momentum = p.mass[0] * p.velocity[0] + p.mass[2] * p.velocity[2];
        assert!((momentum - m * v).norm() < 1e-15 * m, "{momentum:?}");
        // Volume: 2 (2^(-1/3) r)³ = r³ to the rounding of the ratio's cube.
        let vol = p.radius[0].powi(3) + p.radius[2].powi(3);
        assert!((vol - r.powi(3)).abs() < 1e-12 * r.powi(3), "{vol:e}");
        for k in [0, 2] {
            // Inside the parent's sphere: |x_k − x| + r_f ≤ r (they touch
            // it from inside, to rounding).
            let reach = (p.position[k] - x).norm() + p.radius[k];
            assert!(reach <= r * (1.0 + 1e-12), "fragment {k} reaches {reach:e}");
            assert_eq!(p.angular_velocity[k], w, "spin kept");
        }
        // Mass-weighted centre kept; fragments on the axis.
        let centre = 0.5 * (p.position[0] + p.position[2]);
        assert!((centre - x).norm() < 1e-15);
        assert!((p.position[0] - x).normalize().dot(&e) > 1.0 - 1e-12);
        // The kinetic energy change is booked exactly: books + new = old.
        let ke1: f64 = (0..3).map(|k| kinetic_energy(&p, k)).sum();
        assert!(
            (ke1 + lost - ke0).abs() < 1e-14 * ke0,
            "{ke1} + {lost} vs {ke0}"
        );
        // The siblings are excluded; the untouched grain is not.
        assert_eq!(c.siblings().pairs(), &[(0, 2)]);
    }

    #[test]
    fn shrinking_keeps_mass_and_momentum_and_books_the_spin_energy() {
        let mut p = store(&[2e-3]);
        let (m, v) = (p.mass[0], p.velocity[0]);
        let e_rot = 0.5 * p.angular_velocity[0].norm_squared() / p.inv_inertia[0];
        let mut c = rule(0.0);
        let lost = c.shrink(&mut p, &[0]);
        assert_eq!((p.mass[0], p.velocity[0], p.radius[0]), (m, v, 1e-3));
        let e_after = 0.5 * p.angular_velocity[0].norm_squared() / p.inv_inertia[0];
        // I ∝ r²: a quarter of the spin energy is left, the rest is booked.
        assert!((e_after - 0.25 * e_rot).abs() < 1e-12 * e_rot);
        assert!((lost - 0.75 * e_rot).abs() < 1e-12 * e_rot);
        assert_eq!(c.events(), 1);
    }
}
