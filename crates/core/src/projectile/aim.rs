//! `[projectile.aim]`: a shot given as speed, angle to the surface and
//! standoff instead of a start position and velocity.
//!
//! ```toml
//! [projectile.aim]
//! speed = 184.9                 # m/s along the line of flight
//! angle = 20.0                  # degrees between the line of flight and the surface plane (90: normal)
//! standoff = 0.01               # m travelled along the line of flight before first touching the plane
//! impact_point = [-0.1, 0.0, 0.3]   # optional: where the centre's line of flight meets the plane (default: [surface].point)
//! heading = [1.0, 0.0, 0.0]     # optional: the shot's direction along the surface (default: +x, or +y if the normal is along x)
//! ```
//!
//! The plane is the scene's `[surface]` (required with `aim`). The line of
//! flight is `d = −sin(angle)·n + cos(angle)·h`, with `n` the surface
//! normal (out of the soil) and `h` the heading projected onto the plane.
//! The centre of mass starts on the line through `impact_point` along `d`,
//! at the height above the plane where the projectile's lowest point is
//! `standoff · sin(angle)` above it, i.e. `standoff` before first touching
//! the plane along the line of flight. The projectile's axis is `d` (unless
//! `axis` is given). This fills `position` and `velocity`, which must then
//! be left out.

use super::spec::ProjectileSpec;
use crate::contact::V3;
use crate::scene::{SceneError, SurfaceSpec};
use serde::{Deserialize, Serialize};

/// The shot as speed, angle and standoff (see the module docs).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AimSpec {
    /// Impact speed along the line of flight \[m/s\] (> 0).
    pub speed: f64,
    /// Angle between the line of flight and the surface plane \[degrees\],
    /// in (0, 90].
    pub angle: f64,
    /// Travel along the line of flight before the projectile first touches
    /// the surface plane \[m\] (≥ 0).
    pub standoff: f64,
    /// Where the centre's line of flight meets the plane \[m\]. Default: the
    /// `[surface]` point.
    #[serde(default)]
    pub impact_point: Option<[f64; 3]>,
    /// The shot's direction along the surface (projected onto the plane).
    /// Default `+x`, or `+y` when the normal is along `x`.
    #[serde(default)]
    pub heading: Option<[f64; 3]>,
}

/// Sentinel of `position`/`velocity` not given in the scene.
pub(crate) fn unset3() -> [f64; 3] {
    [f64::NAN; 3]
}

fn is_unset(v: &[f64; 3]) -> bool {
    v.iter().all(|x| x.is_nan())
}

fn invalid(key: &str, message: impl Into<String>) -> SceneError {
    SceneError::invalid(format!("projectile.{key}"), message)
}

/// Fills `position` and `velocity` from `aim` (and checks that exactly one
/// of the two ways is used). Errors name `projectile.…` keys.
pub fn resolve(spec: &mut ProjectileSpec, surface: Option<&SurfaceSpec>) -> Result<(), SceneError> {
    let given = (!is_unset(&spec.position), !is_unset(&spec.velocity));
    let Some(aim) = spec.aim.clone() else {
        return match given {
            (true, true) => Ok(()),
            (false, _) => Err(invalid(
                "position",
                "missing; give `position` and `velocity`, or a [projectile.aim] table (speed, angle, standoff)",
            )),
            (true, false) => Err(invalid(
                "velocity",
                "missing; give `position` and `velocity`, or a [projectile.aim] table (speed, angle, standoff)",
            )),
        };
    };
    if given.0 || given.1 {
        let key = if given.0 { "position" } else { "velocity" };
        return Err(invalid(
            key,
            "given together with [projectile.aim]; use one of the two: `position` and `velocity`, or `aim`",
        ));
    }
    let Some(surface) = surface else {
        return Err(invalid(
            "aim",
            "needs the scene's [surface] (point, normal) to aim at; add it, or give `position` and `velocity`",
        ));
    };
    let (position, velocity) = aim_state(spec, &aim, surface)?;
    spec.position = position;
    spec.velocity = velocity;
    Ok(())
}

fn finite_vec(key: &str, v: &[f64; 3]) -> Result<V3, SceneError> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(V3::from(*v))
    } else {
        Err(invalid(
            key,
            format!("{v:?} has a non-finite component; expected three finite numbers"),
        ))
    }
}

/// The start position and velocity of the centre of mass for `aim`.
fn aim_state(
    spec: &ProjectileSpec,
    aim: &AimSpec,
    surface: &SurfaceSpec,
) -> Result<([f64; 3], [f64; 3]), SceneError> {
    if !(aim.speed.is_finite() && aim.speed > 0.0) {
        return Err(invalid(
            "aim.speed",
            format!(
                "{} m/s is not valid; expected a finite speed > 0",
                aim.speed
            ),
        ));
    }
    if !(aim.angle.is_finite() && aim.angle > 0.0 && aim.angle <= 90.0) {
        return Err(invalid(
            "aim.angle",
            format!("{}° is not valid; expected 0 < angle ≤ 90 (degrees to the surface plane; 90: normal)", aim.angle),
        ));
    }
    if !(aim.standoff.is_finite() && aim.standoff >= 0.0) {
        return Err(invalid(
            "aim.standoff",
            format!(
                "{} m is not valid; expected a finite standoff ≥ 0",
                aim.standoff
            ),
        ));
    }
    let n = V3::from(surface.normal);
    let n = if n.norm() > 0.0 && n.norm().is_finite() {
        n / n.norm()
    } else {
        return Err(SceneError::invalid(
            "surface.normal",
            "expected a non-zero finite normal",
        ));
    };
    let heading = match &aim.heading {
        Some(h) => finite_vec("aim.heading", h)?,
        None if n.x.abs() > 0.9 => V3::y(),
        None => V3::x(),
    };
    let along = heading - n * heading.dot(&n);
    let tangent_ok = along.norm() > 1e-9 * heading.norm().max(1.0);
    let theta = aim.angle.to_radians();
    let d = if aim.angle == 90.0 {
        -n
    } else if tangent_ok {
        (-n * theta.sin() + along / along.norm() * theta.cos()).normalize()
    } else {
        return Err(invalid(
            "aim.heading",
            format!("{heading:?} is along the surface normal; give a direction along the surface"),
        ));
    };
    let impact = match &aim.impact_point {
        Some(p) => finite_vec("aim.impact_point", p)?,
        None => finite_vec("aim.impact_point", &surface.point)?,
    };
    // The lowest point's depth below the centre of mass, with the axis the
    // body will have (along `axis`, else the line of flight).
    let mut oriented = spec.clone();
    oriented.velocity = (d * aim.speed).into();
    let shape = spec.shape().map_err(|e| invalid(e.field, e.message))?;
    let down_body = oriented.orientation().inverse() * (-n);
    let reach = shape.support(&down_body);
    let height = reach + aim.standoff * theta.sin();
    // Height of the start above the plane through `impact` (along n).
    let start = impact + (-d) * (height / theta.sin());
    Ok((start.into(), (d * aim.speed).into()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::Scene;

    /// A steel projectile (`body`: its shape keys) aimed by `aim` at the
    /// plane z = `surface_z`; `extra`: more `[projectile]` keys.
    fn scene_of(body: &str, aim: &str, extra: &str, surface_z: f64) -> Result<Scene, SceneError> {
        let text = format!(
            r#"
[simulation]
duration = 1e-4
[[materials]]
name = "steel"
youngs_modulus = 2.1e11
poisson_ratio = 0.3
density = 7850.0
[projectile]
material = "steel"
{body}
{extra}
[projectile.aim]
{aim}
[surface]
point = [0.0, 0.0, {surface_z:?}]
normal = [0.0, 0.0, 1.0]
"#
        );
        Scene::from_toml_str(&text, None)
    }

    /// A 30 mm sphere aimed at the plane z = 0.3.
    fn scene(aim: &str, extra: &str) -> Result<Scene, SceneError> {
        scene_of("shape = \"sphere\"\ndiameter = 0.03", aim, extra, 0.3)
    }

    #[test]
    fn a_normal_shot_starts_standoff_above_the_plane() {
        let s = scene("speed = 187.1\nangle = 90.0\nstandoff = 0.01", "").unwrap();
        let p = s.projectile.unwrap();
        // Lowest point 10 mm above z = 0.3: centre at 0.3 + 0.015 + 0.01.
        assert!((p.position[2] - 0.325).abs() < 1e-12, "{:?}", p.position);
        assert_eq!(&p.position[..2], &[0.0, 0.0]);
        assert!((p.velocity[2] + 187.1).abs() < 1e-12);
    }

    #[test]
    fn an_oblique_shot_crosses_the_plane_at_the_impact_point() {
        let s = scene(
            "speed = 110.1\nangle = 20.0\nstandoff = 0.01\nimpact_point = [-0.1, 0.0, 0.3]",
            "",
        )
        .unwrap();
        let p = s.projectile.unwrap();
        let (x, z) = (p.position[0], p.position[2]);
        let (vx, vz) = (p.velocity[0], p.velocity[2]);
        // Speed and angle (20° below the horizontal, along +x).
        assert!(((vx * vx + vz * vz).sqrt() - 110.1).abs() < 1e-9);
        assert!(((-vz / vx).atan().to_degrees() - 20.0).abs() < 1e-9);
        // The centre's line of flight meets z = 0.3 at x = −0.1.
        let t = (z - 0.3) / -vz;
        assert!((x + vx * t + 0.1).abs() < 1e-12);
        // The lowest point (a sphere: r below the centre) meets the plane
        // after exactly `standoff` along the line of flight.
        let travel = (z - 0.015 - 0.3) / 20f64.to_radians().sin();
        assert!((travel - 0.01).abs() < 1e-12, "{travel}");
    }

    #[test]
    fn a_cylinder_is_aimed_by_its_nose_tip() {
        let p = scene_of(
            "shape = \"cylinder\"\ndiameter = 0.02\nlength = 0.1",
            "speed = 100.0\nangle = 90.0\nstandoff = 0.005",
            "",
            0.0,
        )
        .unwrap()
        .projectile
        .unwrap();
        // A flat-nosed uniform cylinder: the COM is at mid-length, 0.05 m
        // behind the nose face, which starts 5 mm above the plane.
        assert!((p.position[2] - 0.055).abs() < 1e-12, "{:?}", p.position);
    }

    #[test]
    fn both_ways_or_neither_are_refused_with_the_key() {
        let e = scene(
            "speed = 1.0\nangle = 90.0\nstandoff = 0.0",
            "position = [0.0, 0.0, 1.0]",
        )
        .unwrap_err();
        assert_eq!(e.key(), "projectile.position");
        assert!(e.to_string().contains("aim"), "{e}");
        let e = scene("speed = 1.0\nangle = 95.0\nstandoff = 0.0", "").unwrap_err();
        assert_eq!(e.key(), "projectile.aim.angle");
        let e = scene("speed = -1.0\nangle = 90.0\nstandoff = 0.0", "").unwrap_err();
        assert_eq!(e.key(), "projectile.aim.speed");
        let e = scene(
            "speed = 1.0\nangle = 30.0\nstandoff = 0.0\nheading = [0.0, 0.0, 1.0]",
            "",
        )
        .unwrap_err();
        assert_eq!(e.key(), "projectile.aim.heading");
    }
}
