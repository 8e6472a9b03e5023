//! Checks a deserialised scene: ranges, unique names, references between
//! sections, and that every pair of materials that can touch has a law.

use super::error::SceneError;
use super::schema::*;
use crate::projectile::coupling::first_overlap;
use std::collections::HashSet;

type Check = Result<(), SceneError>;

fn ensure(ok: bool, key: impl FnOnce() -> String, msg: impl FnOnce() -> String) -> Check {
    if ok {
        Ok(())
    } else {
        Err(SceneError::invalid(key(), msg()))
    }
}

fn positive(key: &str, v: f64, unit: &str) -> Check {
    ensure(
        v.is_finite() && v > 0.0,
        || key.to_string(),
        || format!("{v} {unit} is not valid; expected a finite number > 0"),
    )
}

fn non_negative(key: &str, v: f64) -> Check {
    ensure(
        v.is_finite() && v >= 0.0,
        || key.to_string(),
        || format!("{v} is not valid; expected a finite number ≥ 0"),
    )
}

fn finite3(key: &str, v: &[f64; 3]) -> Check {
    ensure(
        v.iter().all(|x| x.is_finite()),
        || key.to_string(),
        || format!("{v:?} has a non-finite component"),
    )
}

fn nonzero3(key: &str, v: &[f64; 3]) -> Check {
    finite3(key, v)?;
    ensure(
        v.iter().map(|x| x * x).sum::<f64>() > 0.0,
        || key.to_string(),
        || "a direction must not be the zero vector".to_string(),
    )
}

impl Scene {
    /// Checks every value and cross-reference; the first problem found is returned.
    pub fn validate(&self) -> Check {
        self.validate_simulation()?;
        let names = self.validate_materials()?;
        let material = |key: String, name: &str| {
            ensure(
                names.contains(name),
                || key,
                || {
                    let mut known: Vec<_> = names.iter().copied().collect();
                    known.sort();
                    format!("unknown material \"{name}\"; defined: {known:?}")
                },
            )
        };
        let pairs = self.validate_interactions(&material)?;
        for (i, p) in self.particles.iter().enumerate() {
            let k = |f: &str| format!("particles[{i}].{f}");
            finite3(&k("position"), &p.position)?;
            finite3(&k("velocity"), &p.velocity)?;
            finite3(&k("angular_velocity"), &p.angular_velocity)?;
            positive(&k("radius"), p.radius, "m")?;
            material(k("material"), &p.material)?;
        }
        for (i, f) in self.particle_files.iter().enumerate() {
            material(format!("particle_files[{i}].material"), &f.material)?;
        }
        for (i, w) in self.walls.iter().enumerate() {
            self.validate_wall(i, w, &material)?;
        }
        if let Some(p) = &self.projectile {
            p.validate("projectile")?;
            material("projectile.material".into(), &p.material)?;
        }
        self.validate_crushing(&material)?;
        self.validate_run_sections(&material)?;
        self.validate_formulas()?;
        self.validate_pairs_have_laws(&pairs)?;
        self.validate_projectile_start()
    }

    /// `[[crushing]]`: known materials, each once; strength > 0; ratios in range.
    fn validate_crushing(&self, material: &impl Fn(String, &str) -> Check) -> Check {
        let mut seen = HashSet::new();
        for (i, c) in self.crushing.iter().enumerate() {
            let k = |f: &str| format!("crushing[{i}].{f}");
            material(k("material"), &c.material)?;
            ensure(
                seen.insert(c.material.as_str()),
                || k("material"),
                || format!("\"{}\" has a [[crushing]] entry already", c.material),
            )?;
            positive(&k("strength"), c.strength, "Pa")?;
            if let Some(r) = c.radius_ratio {
                ensure(
                    c.fragments != FragmentModel::Split,
                    || k("radius_ratio"),
                    || {
                        "is not read with fragments = \"split\" (the fragments' radius is \
                         fixed at 2^(-1/3) of the grain's); remove it, or use fragments = \"lump\""
                            .to_string()
                    },
                )?;
                ensure(
                    r.is_finite() && r > 0.0 && r < 1.0,
                    || k("radius_ratio"),
                    || format!("{r} is not valid; expected 0 < radius_ratio < 1"),
                )?;
            }
            ensure(
                c.min_radius_ratio.is_finite()
                    && c.min_radius_ratio > 0.0
                    && c.min_radius_ratio <= 1.0,
                || k("min_radius_ratio"),
                || {
                    format!(
                        "{} is not valid; expected 0 < min_radius_ratio <= 1",
                        c.min_radius_ratio
                    )
                },
            )?;
        }
        ensure(
            self.crushing.is_empty()
                || !matches!(&self.projectile, Some(p) if p.kind == crate::projectile::ProjectileKind::Deformable),
            || "crushing".to_string(),
            || {
                "grain crushing is not coupled to a deformable projectile's contacts yet; \
                 use kind = \"rigid\" or remove [[crushing]]"
                    .to_string()
            },
        )
    }

    /// A projectile must start clear of every `[[particles]]` entry (those of
    /// `[[particle_files]]` are checked when the simulation is assembled).
    fn validate_projectile_start(&self) -> Check {
        let Some(spec) = &self.projectile else {
            return Ok(());
        };
        let Ok(shape) = spec.shape() else {
            return Ok(()); // reported by `validate` above
        };
        let particles = self
            .particles
            .iter()
            .map(|p| (nalgebra::Vector3::from(p.position), p.radius));
        let x_p = nalgebra::Vector3::from(spec.position);
        if let Some((i, overlap)) = first_overlap(&shape, &x_p, &spec.orientation(), particles) {
            return Err(SceneError::invalid(
                "projectile.position",
                format!(
                    "the projectile starts inside the bed: it overlaps particles[{i}] by {overlap:.3e} m; start it clear of the particles (e.g. a standoff above the surface)"
                ),
            ));
        }
        Ok(())
    }

    fn validate_simulation(&self) -> Check {
        let s = &self.simulation;
        positive("simulation.duration", s.duration, "s")?;
        if let TimeStepSpec::Fixed(dt) = s.dt {
            positive("simulation.dt", dt, "s")?;
        }
        ensure(
            s.dt_safety.is_finite() && s.dt_safety > 0.0 && s.dt_safety <= 1.0,
            || "simulation.dt_safety".into(),
            || format!("{} is not valid; expected 0 < dt_safety ≤ 1", s.dt_safety),
        )?;
        finite3("simulation.gravity", &s.gravity)?;
        ensure(
            s.skin.is_finite() && s.skin > 0.0 && s.skin <= 2.0,
            || "simulation.skin".into(),
            || {
                format!(
                    "{} is not valid; expected 0 < skin ≤ 2 (fraction of the largest radius)",
                    s.skin
                )
            },
        )?;
        let g = &s.guards;
        positive("simulation.guards.overlap_warn", g.overlap_warn, "")?;
        ensure(
            g.overlap_abort.is_finite()
                && g.overlap_abort > g.overlap_warn
                && g.overlap_abort < 1.0,
            || "simulation.guards.overlap_abort".into(),
            || {
                format!(
                    "{} is not valid; expected overlap_warn < overlap_abort < 1",
                    g.overlap_abort
                )
            },
        )?;
        positive(
            "simulation.guards.energy_growth_warn",
            g.energy_growth_warn,
            "",
        )?;
        ensure(
            g.energy_growth_abort.is_finite() && g.energy_growth_abort > g.energy_growth_warn,
            || "simulation.guards.energy_growth_abort".into(),
            || {
                format!(
                    "{} is not valid; expected energy_growth_abort > energy_growth_warn",
                    g.energy_growth_abort
                )
            },
        )?;
        if let Some(d) = &g.domain {
            ensure(
                d.iter().all(|x| x.is_finite()) && (0..3).all(|a| d[a] < d[a + 3]),
                || "simulation.guards.domain".into(),
                || {
                    format!("{d:?} is not valid; expected [xmin, ymin, zmin, xmax, ymax, zmax] with min < max")
                },
            )?;
        }
        Ok(())
    }

    fn validate_materials(&self) -> Result<HashSet<&str>, SceneError> {
        let mut names = HashSet::new();
        for (i, m) in self.materials.iter().enumerate() {
            let k = |f: &str| format!("materials[{i}].{f}");
            ensure(
                !m.name.trim().is_empty(),
                || k("name"),
                || "a material needs a non-empty name".into(),
            )?;
            ensure(
                names.insert(m.name.as_str()),
                || k("name"),
                || format!("material \"{}\" is defined twice", m.name),
            )?;
            positive(&k("youngs_modulus"), m.youngs_modulus, "Pa")?;
            ensure(
                m.poisson_ratio.is_finite() && m.poisson_ratio > -1.0 && m.poisson_ratio < 0.5,
                || k("poisson_ratio"),
                || format!("{} is not valid; expected -1 < ν < 0.5", m.poisson_ratio),
            )?;
            positive(&k("density"), m.density, "kg/m³")?;
            if let Some(y) = m.yield_stress {
                positive(&k("yield_stress"), y, "Pa")?;
            }
            if let Some(h) = m.hardening_modulus {
                ensure(
                    m.yield_stress.is_some(),
                    || k("hardening_modulus"),
                    || "hardening needs a `yield_stress` to harden from".into(),
                )?;
                ensure(
                    h.is_finite() && h >= 0.0,
                    || k("hardening_modulus"),
                    || format!("{h} Pa is not valid; expected a finite modulus ≥ 0"),
                )?;
            }
        }
        Ok(names)
    }

    fn validate_interactions(
        &self,
        material: &dyn Fn(String, &str) -> Check,
    ) -> Result<HashSet<(String, String)>, SceneError> {
        let mut pairs = HashSet::new();
        for (i, it) in self.interactions.iter().enumerate() {
            let k = |f: &str| format!("interactions[{i}].{f}");
            material(k("materials"), &it.materials[0])?;
            material(k("materials"), &it.materials[1])?;
            let pair = ordered(&it.materials[0], &it.materials[1]);
            ensure(
                !pairs.contains(&pair),
                || k("materials"),
                || {
                    format!(
                        "the pair {:?} has a second interaction; give each pair one",
                        it.materials
                    )
                },
            )?;
            pairs.insert(pair);
            ensure(
                it.restitution.is_finite() && it.restitution > 0.0 && it.restitution <= 1.0,
                || k("restitution"),
                || format!("{} is not valid; expected 0 < e ≤ 1", it.restitution),
            )?;
            non_negative(&k("friction"), it.friction)?;
            non_negative(&k("rolling_friction"), it.rolling_friction)?;
            match it.model {
                ContactModelKind::Linear => {
                    let kn = it.normal_stiffness.ok_or_else(|| {
                        SceneError::invalid(
                            k("normal_stiffness"),
                            "model \"linear\" needs normal_stiffness [N/m]",
                        )
                    })?;
                    positive(&k("normal_stiffness"), kn, "N/m")?;
                    let kt = it.tangential_stiffness.ok_or_else(|| {
                        SceneError::invalid(
                            k("tangential_stiffness"),
                            "model \"linear\" needs tangential_stiffness [N/m] (e.g. 2/7 of normal_stiffness)",
                        )
                    })?;
                    non_negative(&k("tangential_stiffness"), kt)?;
                    ensure(
                        it.yield_pressure.is_none(),
                        || k("yield_pressure"),
                        || {
                            "yield_pressure is only for model \"hertz-mindlin\" (the Thornton elastic–plastic law); remove it or use model = \"hertz-mindlin\"".to_string()
                        },
                    )?;
                }
                ContactModelKind::HertzMindlin => {
                    for (f, v) in [
                        ("normal_stiffness", it.normal_stiffness),
                        ("tangential_stiffness", it.tangential_stiffness),
                    ] {
                        ensure(
                            v.is_none(),
                            || k(f),
                            || {
                                format!("{f} is only for model \"linear\"; hertz-mindlin derives stiffness from the materials")
                            },
                        )?;
                    }
                    if let Some(py) = it.yield_pressure {
                        positive(&k("yield_pressure"), py, "Pa")?;
                    }
                }
            }
        }
        Ok(pairs)
    }

    fn validate_wall(
        &self,
        i: usize,
        w: &WallSpec,
        material: &dyn Fn(String, &str) -> Check,
    ) -> Check {
        let k = |f: &str| format!("walls[{i}].{f}");
        match w {
            WallSpec::Plane {
                point,
                normal,
                material: m,
            } => {
                finite3(&k("point"), point)?;
                nonzero3(&k("normal"), normal)?;
                material(k("material"), m)
            }
            WallSpec::Box {
                min,
                max,
                material: m,
                ..
            } => {
                finite3(&k("min"), min)?;
                finite3(&k("max"), max)?;
                ensure(
                    (0..3).all(|a| min[a] < max[a]),
                    || k("max"),
                    || format!("box max {max:?} must exceed min {min:?} on every axis"),
                )?;
                material(k("material"), m)
            }
            WallSpec::Cylinder {
                point,
                axis,
                radius,
                material: m,
            } => {
                finite3(&k("point"), point)?;
                nonzero3(&k("axis"), axis)?;
                positive(&k("radius"), *radius, "m")?;
                material(k("material"), m)
            }
        }
    }

    /// Every particle material must have a law with itself, with every other
    /// particle material, with every wall material and with the projectile's.
    fn validate_pairs_have_laws(&self, pairs: &HashSet<(String, String)>) -> Check {
        let mut particle_materials: Vec<(&str, String)> = Vec::new();
        let mut seen = HashSet::new();
        let particle_keys =
            self.particles
                .iter()
                .enumerate()
                .map(|(i, p)| (p.material.as_str(), format!("particles[{i}].material")))
                .chain(
                    self.particle_files.iter().enumerate().map(|(i, f)| {
                        (f.material.as_str(), format!("particle_files[{i}].material"))
                    }),
                )
                .chain(
                    self.bed
                        .iter()
                        .map(|b| (b.material.as_str(), "bed.material".to_string())),
                );
        for (m, key) in particle_keys {
            if seen.insert(m) {
                particle_materials.push((m, key));
            }
        }
        let missing = |a: &str, b: &str, key: &str| {
            ensure(
                pairs.contains(&ordered(a, b)),
                || key.to_string(),
                || {
                    format!("no [[interactions]] entry for materials [\"{a}\", \"{b}\"], which can touch")
                },
            )
        };
        for (i, (a, key)) in particle_materials.iter().enumerate() {
            for (b, _) in &particle_materials[..=i] {
                missing(a, b, key)?;
            }
        }
        for (i, w) in self.walls.iter().enumerate() {
            let m = match w {
                WallSpec::Plane { material, .. }
                | WallSpec::Box { material, .. }
                | WallSpec::Cylinder { material, .. } => material,
            };
            for (a, _) in &particle_materials {
                missing(a, m, &format!("walls[{i}].material"))?;
            }
        }
        if let Some(b) = &self.bed {
            if let Some(w) = &b.wall_material {
                for (a, _) in &particle_materials {
                    missing(a, w, "bed.wall_material")?;
                }
            }
        }
        // A rigid projectile passes through walls, so no projectile–wall law
        // is asked for; a deformable one meets them (friction from the law).
        if let Some(p) = &self.projectile {
            for (a, _) in &particle_materials {
                missing(a, &p.material, "projectile.material")?;
            }
            if p.kind == crate::projectile::ProjectileKind::Deformable {
                for (i, w) in self.walls.iter().enumerate() {
                    let (WallSpec::Plane { material, .. }
                    | WallSpec::Box { material, .. }
                    | WallSpec::Cylinder { material, .. }) = w;
                    missing(material, &p.material, &format!("walls[{i}].material"))?;
                }
            }
        }
        Ok(())
    }
}

fn ordered(a: &str, b: &str) -> (String, String) {
    if a <= b {
        (a.to_string(), b.to_string())
    } else {
        (b.to_string(), a.to_string())
    }
}
