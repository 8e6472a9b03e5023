//! Penetration measures from a projectile trajectory and the soil surface.
//!
//! Inputs: the centre-of-mass trajectory (time, position, velocity samples,
//! in time order), the undisturbed soil surface as a plane (a point `p₀` and
//! the unit normal `n` pointing *out of* the soil), and the projectile's
//! extent: `lead`, how far its foremost point lies ahead of the centre of
//! mass along the line of flight, and `reach`, how far its deepest point lies
//! below the centre of mass along `−n` (sphere: both `R`; otherwise from
//! [`super::shape::Shape::support`]).
//!
//! Definitions (`h(x) = (x − p₀)·n`, the height of the centre above the plane):
//! - **line of flight** `d = v₀/|v₀|`, the direction of the first sample's velocity;
//! - **entry point** `x_s`: where the line `x₀ + s d` crosses the plane
//!   (`s = −h(x₀)/(d·n)`; with `d·n ≥ 0` the line never does, and `x_s` is
//!   the foot of `x₀` on the plane);
//! - **entry time**: the first sample at which the projectile touches the
//!   plane, `h(x) ≤ reach`;
//! - **depth along the line of flight** (the seed's "horizontal",
//!   `penetration.horizontal_m`): `(x_f − x_s)·d + lead`, the travel of the
//!   foremost point beyond the entry point (the foremost point's own line of
//!   flight is the centre's, shifted along `d`, so it enters at `x_s` too);
//!   its largest value from the entry on is kept as well
//!   (`penetration.max_horizontal_m`: after a ricochet the final one is
//!   negative, the projectile having come back out);
//! - **deviation across it** (the seed's "vertical",
//!   `penetration.vertical_m`): `|(x_f − x_s) − ((x_f − x_s)·d) d|`, with the
//!   vector kept for a signed component;
//! - **normal depth** (`penetration.normal_m`): `max(0, reach − h(x_f))`, the
//!   deepest point's depth below the plane at the end; its largest value over
//!   the trajectory is kept as well;
//! - **time to stop**: the earliest sample time from which the speed stays
//!   below `stop_speed` to the end of the record (a momentary slowdown is
//!   not a stop); none if the last sample is faster;
//! - **final resting point** `x_f`: the centre at the time to stop, else at
//!   the last sample;
//! - **ricochet**: after entry, a sample where the whole projectile is above
//!   the plane (`h > reach`) *and* moving away from it (`v·n > 0`);
//! - **skidding**: no ricochet, and the largest normal depth stays below
//!   `depth_fraction × diameter` while the centre travels more than
//!   `travel_diameters × diameter` parallel to the plane after entry.
//!
//! Skidding and ricochet are evaluated on the record given: a run cut short
//! may not have shown them yet. The summary's `skidding` is true for either.

use crate::contact::V3;

/// One sample of the projectile's centre-of-mass motion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrajectorySample {
    /// Time \[s\].
    pub time: f64,
    /// Centre of mass \[m\].
    pub position: V3,
    /// Velocity of the centre of mass \[m/s\].
    pub velocity: V3,
}

/// The undisturbed soil surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfacePlane {
    /// A point of the surface \[m\].
    pub point: V3,
    /// Unit normal pointing out of the soil (into the air).
    pub normal: V3,
}

/// How far the projectile extends from its centre of mass.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProjectileExtent {
    /// Foremost point ahead of the centre along the line of flight \[m\].
    pub lead: f64,
    /// Deepest point below the centre along `−n` \[m\].
    pub reach: f64,
}

/// Thresholds of the skidding, ricochet and stop criteria.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SkidCriteria {
    /// Projectile diameter \[m\].
    pub diameter: f64,
    /// Skidding: normal depth below this fraction of the diameter. Default 0.5.
    pub depth_fraction: f64,
    /// Skidding: travel along the surface beyond this many diameters. Default 3.
    pub travel_diameters: f64,
    /// Stopped: speed below this \[m/s\]. Default 0.1 m/s.
    pub stop_speed: f64,
}

impl SkidCriteria {
    /// The default thresholds for a projectile of diameter `diameter`.
    pub fn for_diameter(diameter: f64) -> Self {
        Self {
            diameter,
            depth_fraction: 0.5,
            travel_diameters: 3.0,
            stop_speed: 0.1,
        }
    }
}

/// How the impact went.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ImpactOutcome {
    /// The projectile never touched the surface.
    NoImpact,
    /// It entered the soil (and stayed in, or the record ends inside).
    Penetration,
    /// It travelled along the surface without getting deep.
    Skidding,
    /// It left the surface moving away from it.
    Ricochet,
}

/// Penetration measures of one trajectory (see the module notes).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PenetrationMeasures {
    /// Unit line-of-flight direction `d`.
    pub line_of_flight: V3,
    /// Entry point `x_s` on the plane \[m\].
    pub entry_point: V3,
    /// First time the projectile touches the plane \[s\].
    pub entry_time: Option<f64>,
    /// Depth along the line of flight (`penetration.horizontal_m`) \[m\].
    pub depth_along_line: f64,
    /// Largest depth along the line of flight from the entry on
    /// (`penetration.max_horizontal_m`; the final depth where it never
    /// entered) \[m\].
    pub max_depth_along_line: f64,
    /// Deviation across the line of flight (`penetration.vertical_m`) \[m\].
    pub deviation_across_line: f64,
    /// The deviation as a vector (normal to `d`) \[m\].
    pub deviation_vector: V3,
    /// Final depth of the deepest point below the plane (`penetration.normal_m`) \[m\].
    pub normal_depth: f64,
    /// Largest depth of the deepest point below the plane over the record \[m\].
    pub max_normal_depth: f64,
    /// Final resting point of the centre of mass \[m\].
    pub final_point: V3,
    /// Velocity at the final point \[m/s\].
    pub final_velocity: V3,
    /// Time to stop \[s\], if the projectile stopped.
    pub stop_time: Option<f64>,
    /// Outcome.
    pub outcome: ImpactOutcome,
}

impl PenetrationMeasures {
    /// The summary's `skidding`: skidding or ricochet.
    pub fn skidding(&self) -> bool {
        matches!(
            self.outcome,
            ImpactOutcome::Skidding | ImpactOutcome::Ricochet
        )
    }
}

/// Why measures cannot be taken.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MeasureError {
    /// No samples.
    #[error("the trajectory has no samples")]
    Empty,
    /// The first velocity is zero or not finite: no line of flight.
    #[error("the initial velocity {0:?} gives no line of flight")]
    NoLineOfFlight([f64; 3]),
    /// The surface normal is zero or not finite.
    #[error("the surface normal {0:?} is not a direction")]
    BadNormal([f64; 3]),
}

/// Measures of `samples` (time order) against `surface`.
pub fn measure(
    samples: &[TrajectorySample],
    surface: &SurfacePlane,
    extent: &ProjectileExtent,
    criteria: &SkidCriteria,
) -> Result<PenetrationMeasures, MeasureError> {
    let first = samples.first().ok_or(MeasureError::Empty)?;
    let n = surface.normal;
    let nn = n.norm();
    if !(nn.is_finite() && nn > 0.0) {
        return Err(MeasureError::BadNormal([n.x, n.y, n.z]));
    }
    let n = n / nn;
    let v0 = first.velocity;
    let s0 = v0.norm();
    if !(s0.is_finite() && s0 > 0.0) {
        return Err(MeasureError::NoLineOfFlight([v0.x, v0.y, v0.z]));
    }
    let d = v0 / s0;
    let height = |x: &V3| (x - surface.point).dot(&n);
    let h0 = height(&first.position);
    let dn = d.dot(&n);
    let entry_point = if dn < 0.0 {
        first.position - d * (h0 / dn)
    } else {
        first.position - n * h0
    };
    let entry = samples
        .iter()
        .position(|s| height(&s.position) <= extent.reach);

    let stop = samples
        .iter()
        .rposition(|s| s.velocity.norm() >= criteria.stop_speed)
        .map_or(Some(0), |k| (k + 1 < samples.len()).then_some(k + 1))
        .map(|k| k.max(entry.unwrap_or(0)));
    let last = samples.len() - 1;
    let fin = &samples[stop.unwrap_or(last)];
    let along = (fin.position - entry_point).dot(&d);
    let dev = (fin.position - entry_point) - d * along;
    let depth_of = |x: &V3| (extent.reach - height(x)).max(0.0);

    let outcome = match entry {
        None => ImpactOutcome::NoImpact,
        Some(k0) => {
            let after = &samples[k0..];
            let ricochet = after
                .iter()
                .any(|s| height(&s.position) > extent.reach && s.velocity.dot(&n) > 0.0);
            let max_depth = after
                .iter()
                .fold(0.0f64, |m, s| m.max(depth_of(&s.position)));
            let x_in = samples[k0].position;
            let travel = after.iter().fold(0.0f64, |m, s| {
                let t = s.position - x_in;
                m.max((t - n * t.dot(&n)).norm())
            });
            if ricochet {
                ImpactOutcome::Ricochet
            } else if max_depth < criteria.depth_fraction * criteria.diameter
                && travel > criteria.travel_diameters * criteria.diameter
            {
                ImpactOutcome::Skidding
            } else {
                ImpactOutcome::Penetration
            }
        }
    };
    let depth_along = |x: &V3| (x - entry_point).dot(&d) + extent.lead;
    let max_along = entry.map_or(along + extent.lead, |k0| {
        samples[k0..]
            .iter()
            .fold(f64::NEG_INFINITY, |m, s| m.max(depth_along(&s.position)))
    });
    Ok(PenetrationMeasures {
        line_of_flight: d,
        entry_point,
        entry_time: entry.map(|k| samples[k].time),
        depth_along_line: along + extent.lead,
        max_depth_along_line: max_along,
        deviation_across_line: dev.norm(),
        deviation_vector: dev,
        normal_depth: depth_of(&fin.position),
        max_normal_depth: samples
            .iter()
            .fold(0.0f64, |m, s| m.max(depth_of(&s.position))),
        final_point: fin.position,
        final_velocity: fin.velocity,
        stop_time: stop.map(|k| samples[k].time),
        outcome,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const D: f64 = 0.03;

    /// The plane z = 0, normal +z.
    fn ground() -> SurfacePlane {
        SurfacePlane {
            point: V3::zeros(),
            normal: V3::z(),
        }
    }

    /// A sphere of diameter `D`: lead and reach are its radius.
    fn ball_extent() -> ProjectileExtent {
        ProjectileExtent {
            lead: D / 2.0,
            reach: D / 2.0,
        }
    }

    fn sample(time: f64, position: V3, velocity: V3) -> TrajectorySample {
        TrajectorySample {
            time,
            position,
            velocity,
        }
    }

    /// Uniform deceleration from `v0` along `dir` starting at `x0`, stopping
    /// after `depth` of travel beyond `x_in` (reached at `t_in`), then at rest.
    fn decelerating(
        x0: V3,
        dir: V3,
        v0: f64,
        t_in: f64,
        depth: f64,
        drift: V3,
    ) -> Vec<TrajectorySample> {
        let a = v0 * v0 / (2.0 * depth);
        let t_stop = t_in + v0 / a;
        let mut out = Vec::new();
        let dt = 1e-5;
        for k in 0..=((t_stop + 2e-3) / dt) as usize {
            let t = k as f64 * dt;
            let (s, v) = if t <= t_in {
                (v0 * t, v0)
            } else if t <= t_stop {
                let u = t - t_in;
                (v0 * t_in + v0 * u - 0.5 * a * u * u, v0 - a * u)
            } else {
                (v0 * t_in + depth, 0.0)
            };
            // A sideways drift that grows with the depth travelled inside.
            let inside = (s - v0 * t_in).max(0.0) / depth;
            out.push(sample(t, x0 + dir * s + drift * inside, dir * v));
        }
        out
    }

    #[test]
    fn normal_impact_into_a_horizontal_surface() {
        let surface = ground();
        let ext = ball_extent();
        // COM starts 0.1 m up, reaches the surface-touching height 0.015 m
        // after 0.085 m, then travels 0.2 m inside, drifting 0.01 m sideways.
        let v0 = 187.1;
        let t_in = 0.085 / v0;
        let traj = decelerating(
            V3::new(0.0, 0.0, 0.1),
            -V3::z(),
            v0,
            t_in,
            0.2,
            V3::new(0.01, 0.0, 0.0),
        );
        let m = measure(&traj, &surface, &ext, &SkidCriteria::for_diameter(D)).unwrap();
        assert_eq!(m.outcome, ImpactOutcome::Penetration);
        assert!(!m.skidding());
        assert!((m.entry_point - V3::zeros()).norm() < 1e-15);
        // COM ends at z = 0.1 − 0.085 − 0.2 = −0.185: the nose at −0.2.
        assert!(
            (m.depth_along_line - 0.2).abs() < 1e-12,
            "{}",
            m.depth_along_line
        );
        assert!((m.deviation_across_line - 0.01).abs() < 1e-12);
        assert!((m.normal_depth - 0.2).abs() < 1e-12);
        assert!((m.max_normal_depth - 0.2).abs() < 1e-12);
        let t_stop = t_in + 2.0 * 0.2 / v0;
        let ts = m.stop_time.unwrap();
        // Speed < 0.1 m/s from the sample at or after t_stop − 0.1/a.
        assert!(ts <= t_stop + 1e-5 && ts >= t_stop - 1e-4, "{ts} {t_stop}");
        assert!(m.entry_time.unwrap() <= t_in + 1e-5);
    }

    #[test]
    fn horizontal_shot_into_the_front_face_of_a_container() {
        // The seed's set-up: the container's front face is the plane x = 0
        // (soil at x > 0, normal −x), the shot flies along +x and the
        // projectile sinks 0.05 m (gravity and lift) while travelling 0.21 m.
        let surface = SurfacePlane {
            point: V3::zeros(),
            normal: -V3::x(),
        };
        let ext = ball_extent();
        let traj = decelerating(
            V3::new(-0.05, 0.0, 0.2),
            V3::x(),
            153.1,
            0.035 / 153.1,
            0.21,
            V3::new(0.0, 0.0, -0.05),
        );
        let m = measure(&traj, &surface, &ext, &SkidCriteria::for_diameter(D)).unwrap();
        assert_eq!(m.outcome, ImpactOutcome::Penetration);
        assert!((m.entry_point - V3::new(0.0, 0.0, 0.2)).norm() < 1e-15);
        // Nose travel beyond the entry point: COM at x = 0.195, plus lead.
        assert!(
            (m.depth_along_line - 0.21).abs() < 1e-12,
            "{}",
            m.depth_along_line
        );
        assert!((m.deviation_across_line - 0.05).abs() < 1e-12);
        assert!((m.deviation_vector - V3::new(0.0, 0.0, -0.05)).norm() < 1e-12);
    }

    #[test]
    fn shallow_oblique_shot_skids() {
        // 20° onto a horizontal surface; the projectile's lowest point dips
        // 5 mm below the surface and it runs 0.3 m along it, slowing down.
        let surface = ground();
        let ext = ball_extent();
        let a = 20f64.to_radians();
        let d = V3::new(a.cos(), 0.0, -a.sin());
        let mut traj = Vec::new();
        let dt = 1e-5;
        let x0 = V3::new(-0.1, 0.0, 0.015 + 0.1 * a.tan());
        // 100 steps to the touching height: 0.1 m / cos 20° along d.
        let v_in = 0.1 / a.cos() / (100.0 * dt);
        for k in 0..=100 {
            traj.push(sample(
                k as f64 * dt,
                x0 + d * (v_in * k as f64 * dt),
                d * v_in,
            ));
        }
        let x_in = traj.last().unwrap().position;
        for k in 1..=300 {
            let s = 0.3 * k as f64 / 300.0;
            let dip = 0.005 * (std::f64::consts::PI * s / 0.3).sin();
            let v = 80.0 * (1.0 - s / 0.3);
            traj.push(sample(
                (100 + k) as f64 * dt,
                x_in + V3::new(s, 0.0, -dip),
                V3::new(v, 0.0, 0.0),
            ));
        }
        let m = measure(&traj, &surface, &ext, &SkidCriteria::for_diameter(D)).unwrap();
        assert_eq!(m.outcome, ImpactOutcome::Skidding);
        assert!(m.skidding());
        assert!(
            (m.max_normal_depth - 0.005).abs() < 1e-12,
            "{}",
            m.max_normal_depth
        );
    }

    #[test]
    fn leaving_the_surface_upwards_is_ricochet() {
        let surface = ground();
        let ext = ball_extent();
        let mut traj = Vec::new();
        for k in 0..=200 {
            let t = k as f64 * 1e-5;
            // A V: down to 0.01 m below the touching height, then back up.
            let s = t * 100.0;
            let z = 0.015 + (s - 0.1).abs() * 0.1 - 0.01;
            let vz = if s < 0.1 { -10.0 } else { 10.0 };
            traj.push(sample(t, V3::new(s, 0.0, z), V3::new(100.0, 0.0, vz)));
        }
        let m = measure(&traj, &surface, &ext, &SkidCriteria::for_diameter(D)).unwrap();
        assert_eq!(m.outcome, ImpactOutcome::Ricochet);
        assert!(m.skidding());
        assert!(m.stop_time.is_none());
        assert_eq!(m.final_point, traj.last().unwrap().position);
    }

    #[test]
    fn a_ball_that_comes_back_out_keeps_its_largest_depth() {
        // Straight down at 10 m/s from z = 0.05, the centre down to −0.005
        // (the front 0.02 below the entry point), then straight back up.
        let ext = ball_extent();
        let traj: Vec<_> = (0..=200)
            .map(|k| {
                let t = k as f64 * 1e-4;
                let (z, vz) = if k <= 100 {
                    (0.05 - 0.055 * t / 0.01, -10.0)
                } else {
                    (-0.005 + 0.055 * (t - 0.01) / 0.01, 10.0)
                };
                sample(t, V3::new(0.0, 0.0, z), V3::new(0.0, 0.0, vz))
            })
            .collect();
        let m = measure(&traj, &ground(), &ext, &SkidCriteria::for_diameter(D)).unwrap();
        assert_eq!(m.outcome, ImpactOutcome::Ricochet);
        // Final: the front 0.05 − 0.015 = 0.035 above the entry point.
        assert!((m.depth_along_line + 0.035).abs() < 1e-12, "{m:?}");
        // Largest: −(−0.005) + 0.015 = 0.02 (a sample lies at the turn).
        assert!((m.max_depth_along_line - 0.02).abs() < 1e-12, "{m:?}");
    }

    #[test]
    fn flying_past_is_no_impact() {
        let surface = ground();
        let ext = ball_extent();
        let traj: Vec<_> = (0..10)
            .map(|k| sample(k as f64, V3::new(k as f64, 0.0, 1.0), V3::x()))
            .collect();
        let m = measure(&traj, &surface, &ext, &SkidCriteria::for_diameter(D)).unwrap();
        assert_eq!(m.outcome, ImpactOutcome::NoImpact);
        assert!(m.entry_time.is_none() && m.normal_depth == 0.0);
    }

    #[test]
    fn a_momentary_slowdown_is_not_a_stop() {
        let surface = SurfacePlane {
            point: V3::new(0.0, 0.0, 10.0),
            normal: V3::z(),
        };
        let ext = ProjectileExtent {
            lead: 0.0,
            reach: 0.0,
        };
        let speeds: [f64; 6] = [5.0, 0.01, 3.0, 0.05, 0.02, 0.0];
        let traj: Vec<_> = speeds
            .iter()
            .enumerate()
            .map(|(k, &v)| {
                sample(
                    k as f64,
                    V3::new(0.0, 0.0, -(k as f64)),
                    -V3::z() * v.max(1e-3),
                )
            })
            .collect();
        let m = measure(&traj, &surface, &ext, &SkidCriteria::for_diameter(D)).unwrap();
        assert_eq!(m.stop_time, Some(3.0));
        assert_eq!(m.final_point, V3::new(0.0, 0.0, -3.0));
    }

    #[test]
    fn bad_input_is_an_error_not_a_panic() {
        let surface = ground();
        let ext = ProjectileExtent {
            lead: 0.0,
            reach: 0.0,
        };
        let c = SkidCriteria::for_diameter(D);
        assert_eq!(measure(&[], &surface, &ext, &c), Err(MeasureError::Empty));
        let still = [sample(0.0, V3::zeros(), V3::zeros())];
        assert!(matches!(
            measure(&still, &surface, &ext, &c),
            Err(MeasureError::NoLineOfFlight(_))
        ));
        let bad = SurfacePlane {
            point: V3::zeros(),
            normal: V3::new(f64::NAN, 0.0, 0.0),
        };
        let moving = [sample(0.0, V3::zeros(), V3::x())];
        assert!(matches!(
            measure(&moving, &bad, &ext, &c),
            Err(MeasureError::BadNormal(_))
        ));
    }
}
