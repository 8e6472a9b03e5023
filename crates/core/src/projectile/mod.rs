//! The projectile: its scene table, surface, rigid-body motion, contact with
//! particles, and penetration measures.
//!
//! - [`spec`]: the `[projectile]` TOML table and its validation;
//! - [`shape`]: sphere or cylinder with a flat, hemispherical, tangent-ogive
//!   or conical nose as an exact signed distance, with volume, centre of mass
//!   and inertia ([`profile`] and [`mass`] hold the meridional section and
//!   its moments);
//! - [`rigid`]: the 6-DOF body and its velocity-Verlet steps;
//! - [`contact`]: the force between one particle and the projectile surface
//!   through the engine's own contact laws, with exact action = reaction;
//! - [`measures`]: depth along and across the line of flight, normal depth,
//!   resting point, time to stop, skidding and ricochet;
//! - [`coupling`]: the projectile in the time loop (candidates, forces with
//!   exact reaction, kicks and drift, books, trajectory record).

pub mod aim;
pub mod contact;
pub mod coupling;
pub mod deformable;
pub mod fe;
pub mod mass;
pub mod measures;
pub mod profile;
pub mod rigid;
pub mod shape;
pub mod spec;
pub mod trajectory;

pub use contact::{particle_contact, ParticleKinematics, ProjectileContact, ProjectileKinematics};
pub use coupling::{ProjectileCoupling, ProjectileSample, ProjectileState};
pub use measures::{
    measure, ImpactOutcome, MeasureError, PenetrationMeasures, ProjectileExtent, SkidCriteria,
    SurfacePlane, TrajectorySample,
};
pub use rigid::RigidBody;
pub use shape::{Geometry, Nose, Shape, SurfaceFeature, SurfacePoint};
pub use spec::{NoseKind, ProjectileKind, ProjectileShapeKind, ProjectileSpec};
