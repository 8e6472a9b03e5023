//! One particle against the FE surface triangles: closest feature,
//! the engine's contact law, and the force split to the nodes.
//!
//! Geometry: the particle centre `c` is projected on a triangle (Ericson,
//! *Real-Time Collision Detection*, 2005, §5.1.5): the closest point lies in
//! the face, on an edge or at a vertex, with barycentric weights `w`. Over a
//! set of triangles the single closest point is taken (ties: the lowest
//! triangle index), so a point on an edge or vertex shared by several
//! triangles is counted once. In the face region the normal is the
//! triangle's outward normal and the gap `s = (c − q)·n` is signed (a centre
//! behind the face gives `δ > r`: the tunnelling guard's quantity); on an
//! edge or vertex `n = (c − q)/|c − q|`. Overlap `δ = r − s`.
//!
//! Force: the pair's law through [`crate::contact::kernel::evaluate`], with
//! the wall convention (`a_i = r − δ`, `a_j = 0`), the surface velocity
//! `Σ w_k v_k`, `R* = r` (the facets are flat), and the apparent mass of the
//! surface point `m_c = (Σ w_k²/m_k)⁻¹` in `m*`. The weights `w_k`
//! ([`super::contact_patch`]): the barycentric weights of `q` on its
//! triangle for a contact radius small against the facet, else Hertz's
//! pressure over the contact patch. The reaction `−F` goes to the nodes as
//! `−w_k F` (plus, for a patch, a self-equilibrated couple): `Σ_k` of it is
//! `−F` and its moment is `−q × F` — force and moment are conserved exactly
//! (the particle's rolling torque, if any, has no nodal counterpart).

use super::contact_patch::{nodal_reactions, patch_weights, NodeWeights, Patch, PATCH_NODES};
use crate::contact::kernel::{evaluate, ContactInput};
use crate::contact::{ContactStats, NormalLaw, RollingMode, TangentialMode, V3};
use crate::materials::PairParams;
use crate::projectile::contact::ParticleKinematics;

/// Where on a triangle the closest point lies.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Region {
    /// Inside the face.
    Face,
    /// On edge `k` (from vertex k to vertex k+1 mod 3).
    Edge(u8),
    /// At vertex `k`.
    Vertex(u8),
}

/// The closest point of a triangle to a query point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrianglePoint {
    /// Closest point \[m\].
    pub point: V3,
    /// Barycentric weights (sum 1, all ≥ 0).
    pub weights: [f64; 3],
    /// Face, edge or vertex.
    pub region: Region,
}

/// Closest point of triangle `(a, b, c)` to `p` (Ericson's region test).
pub fn closest_point(p: &V3, a: &V3, b: &V3, c: &V3) -> TrianglePoint {
    let at = |w: [f64; 3], region| TrianglePoint {
        point: a * w[0] + b * w[1] + c * w[2],
        weights: w,
        region,
    };
    let (ab, ac, ap) = (b - a, c - a, p - a);
    let (d1, d2) = (ab.dot(&ap), ac.dot(&ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return at([1.0, 0.0, 0.0], Region::Vertex(0));
    }
    let bp = p - b;
    let (d3, d4) = (ab.dot(&bp), ac.dot(&bp));
    if d3 >= 0.0 && d4 <= d3 {
        return at([0.0, 1.0, 0.0], Region::Vertex(1));
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        let t = d1 / (d1 - d3);
        return at([1.0 - t, t, 0.0], Region::Edge(0));
    }
    let cp = p - c;
    let (d5, d6) = (ab.dot(&cp), ac.dot(&cp));
    if d6 >= 0.0 && d5 <= d6 {
        return at([0.0, 0.0, 1.0], Region::Vertex(2));
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        let t = d2 / (d2 - d6);
        return at([1.0 - t, 0.0, t], Region::Edge(2));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        let t = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return at([0.0, 1.0 - t, t], Region::Edge(1));
    }
    let denom = 1.0 / (va + vb + vc);
    let (v, w) = (vb * denom, vc * denom);
    at([1.0 - v - w, v, w], Region::Face)
}

/// The closest point over triangles `candidates` of `triangles` (node
/// positions `x`): (triangle, point); ties go to the lowest index.
pub fn closest_on_surface(
    p: &V3,
    triangles: &[[u32; 3]],
    x: &[V3],
    candidates: &[u32],
) -> Option<(u32, TrianglePoint)> {
    let mut best: Option<(f64, u32, TrianglePoint)> = None;
    for &t in candidates {
        let [i, j, k] = triangles[t as usize].map(|n| x[n as usize]);
        let q = closest_point(p, &i, &j, &k);
        let d2 = (p - q.point).norm_squared();
        let better = match best {
            None => true,
            Some((bd, bt, _)) => d2 < bd || (d2 == bd && t < bt),
        };
        if better {
            best = Some((d2, t, q));
        }
    }
    best.map(|(_, t, q)| (t, q))
}

/// The FE surface state a contact reads.
pub struct SurfaceState<'a> {
    /// Node positions \[m\].
    pub x: &'a [V3],
    /// Predicted full-step node velocities \[m/s\].
    pub v: &'a [V3],
    /// Half-step node velocities \[m/s\].
    pub v_half: &'a [V3],
    /// Node masses \[kg\].
    pub mass: &'a [f64],
}

/// A touching particle–surface contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfaceContact {
    /// Force on the particle \[N\].
    pub force: V3,
    /// Torque on the particle about its centre \[N·m\].
    pub torque: V3,
    /// The nodes and the force on each \[N\]: `nodal[..nodes]`.
    pub nodal: [(u32, V3); PATCH_NODES],
    /// Nodes loaded.
    pub nodes: usize,
    /// Overlap \[m\].
    pub overlap: f64,
    /// Contact point \[m\].
    pub point: V3,
    /// Unit normal from the surface to the particle.
    pub normal: V3,
}

impl SurfaceContact {
    /// The nodes and the reaction on each \[N\].
    pub fn nodal(&self) -> &[(u32, V3)] {
        &self.nodal[..self.nodes]
    }
}

/// The contact of `particle` with triangle `tri` (outward, nodes `tri`) at
/// its closest point `tp`, or `None` if they do not touch. `hist`: the
/// pair's spring histories and δ_max (as for every contact). `patch`: the
/// surface triangles, the particle's candidates among them and the contact
/// radius over `√(r δ)`, to spread the load over the contact patch; `None`:
/// the point split on `tri`.
#[allow(clippy::too_many_arguments)]
#[inline]
pub fn surface_contact<L: NormalLaw, T: TangentialMode, R: RollingMode>(
    params: &PairParams,
    particle: &ParticleKinematics,
    tri: [u32; 3],
    tp: &TrianglePoint,
    s: &SurfaceState,
    patch: Option<Patch>,
    hist: (&mut V3, &mut V3, &mut V3, &mut f64),
    dt: f64,
    stats: &mut ContactStats,
) -> Option<SurfaceContact> {
    let ri = particle.radius;
    let [a, b, c] = tri.map(|k| s.x[k as usize]);
    let d = particle.position - tp.point;
    let (gap, n) = if tp.region == Region::Face {
        let nf = (b - a).cross(&(c - a)).normalize();
        (d.dot(&nf), nf)
    } else {
        let g = d.norm();
        if g == 0.0 {
            return None;
        }
        (g, d / g)
    };
    let delta = ri - gap;
    if delta <= 0.0 {
        return None;
    }
    let weights = match patch {
        Some(p) => {
            let a = p.scale * (ri * delta).sqrt();
            patch_weights(
                &tp.point,
                a,
                tri,
                tp.weights,
                p.triangles,
                s.x,
                p.candidates,
            )
        }
        None => NodeWeights::point(tri, tp.weights),
    };
    let blend = |f: &[V3]| weights.blend(f);
    let mi = particle.mass;
    let m_star = mi / (1.0 + mi / weights.apparent_mass(s.mass));
    let spin = T::ACTIVE || R::ACTIVE;
    let c_in = ContactInput {
        n,
        delta,
        r_star: ri,
        m_star,
        a_i: ri - delta,
        a_j: 0.0,
        v_rel: particle.velocity - blend(s.v),
        w_i: if spin {
            particle.angular_velocity
        } else {
            V3::zeros()
        },
        w_j: V3::zeros(),
        i_roll: if R::ACTIVE {
            particle.inertia + mi * ri * ri
        } else {
            0.0
        },
        i_spin: if R::ACTIVE { particle.inertia } else { 0.0 },
        half: if spin {
            (
                particle.velocity_half - blend(s.v_half),
                particle.angular_velocity_half,
                V3::zeros(),
            )
        } else {
            (V3::zeros(), V3::zeros(), V3::zeros())
        },
        // The surface does not spin (ω_j = 0).
        w_last: if R::ACTIVE {
            crate::contact::rolling::last_spin(
                &particle.angular_velocity_half,
                &particle.angular_velocity,
                false,
            )
        } else {
            V3::zeros()
        },
    };
    let (ht, hr, hm, hn) = hist;
    let (f, t_i, _) = evaluate::<L, T, R>(params, &c_in, ht, hr, hm, hn, dt, stats);
    stats.contacts += 1;
    let mut nodal = [(0, V3::zeros()); PATCH_NODES];
    let nodes = nodal_reactions(&weights, &f, &tp.point, s.x, &mut nodal).unwrap_or_else(|| {
        let point = NodeWeights::point(tri, tp.weights);
        // The point split needs no couple: always Some.
        nodal_reactions(&point, &f, &tp.point, s.x, &mut nodal).unwrap_or(0)
    });
    Some(SurfaceContact {
        force: f,
        torque: t_i,
        nodal,
        nodes,
        overlap: delta,
        point: tp.point,
        normal: n,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::friction::Coulomb;
    use crate::contact::hertz_mindlin::Hertz;
    use crate::contact::rolling::NoRolling;

    #[test]
    fn regions_and_weights() {
        let (a, b, c) = (V3::zeros(), V3::x(), V3::y());
        let f = closest_point(&V3::new(0.2, 0.3, 1.0), &a, &b, &c);
        assert_eq!(f.region, Region::Face);
        assert!((f.point - V3::new(0.2, 0.3, 0.0)).norm() < 1e-15);
        let e = closest_point(&V3::new(0.5, -1.0, 0.3), &a, &b, &c);
        assert_eq!(e.region, Region::Edge(0));
        assert!((e.weights[0] - 0.5).abs() < 1e-15);
        let v = closest_point(&V3::new(2.0, -1.0, 0.0), &a, &b, &c);
        assert_eq!(v.region, Region::Vertex(1));
        let h = closest_point(&V3::new(0.8, 0.8, 0.0), &a, &b, &c);
        assert_eq!(h.region, Region::Edge(1));
        // A point above the shared diagonal of a quad: one contact, the
        // lower-index triangle's.
        let x = [V3::zeros(), V3::x(), V3::new(1.0, 1.0, 0.0), V3::y()];
        let tris = [[0, 1, 2], [0, 2, 3]];
        let (t, q) = closest_on_surface(&V3::new(0.5, 0.5, 0.1), &tris, &x, &[1, 0]).unwrap();
        assert_eq!(t, 0);
        assert!(matches!(q.region, Region::Edge(_)));
    }

    fn params() -> PairParams {
        PairParams {
            e_star: 1.0e9,
            g_star: 0.4e9,
            damping: 0.0,
            damping_tn: 1.0,
            friction: 0.5,
            ..Default::default()
        }
    }

    #[test]
    fn hertz_on_a_facet_and_exact_force_and_moment_on_the_nodes() {
        let x = [
            V3::new(-1.0, -1.0, 0.0),
            V3::new(2.0, -1.0, 0.1),
            V3::new(-1.0, 2.0, -0.1),
        ];
        let (v, m) = ([V3::zeros(); 3], [1.0; 3]);
        let s = SurfaceState {
            x: &x,
            v: &v,
            v_half: &v,
            mass: &m,
        };
        let r = 0.01;
        let q0 = closest_point(&V3::zeros(), &x[0], &x[1], &x[2]);
        let nf = (x[1] - x[0]).cross(&(x[2] - x[0])).normalize();
        let delta = 1e-4;
        let centre = q0.point + nf * (r - delta);
        let tp = closest_point(&centre, &x[0], &x[1], &x[2]);
        let particle = ParticleKinematics {
            position: centre,
            velocity: V3::new(0.3, 0.1, 0.0),
            angular_velocity: V3::new(0.0, 5.0, 1.0),
            velocity_half: V3::new(0.3, 0.1, 0.0),
            angular_velocity_half: V3::new(0.0, 5.0, 1.0),
            radius: r,
            mass: 0.01,
            inertia: 4e-7,
        };
        let (mut ht, mut hr, mut hm) = (V3::zeros(), V3::zeros(), V3::zeros());
        let mut stats = ContactStats::default();
        let c = surface_contact::<Hertz, Coulomb, NoRolling>(
            &params(),
            &particle,
            [0, 1, 2],
            &tp,
            &s,
            None,
            (&mut ht, &mut hr, &mut hm, &mut 0.0),
            1e-6,
            &mut stats,
        )
        .unwrap();
        // Normal force: Hertz with R* = r, F = 4/3 E* √(R δ) δ (no damping here).
        let hertz = 4.0 / 3.0 * 1.0e9 * (r * delta).sqrt() * delta;
        assert!((c.force.dot(&nf) / hertz - 1.0).abs() < 1e-12);
        assert!(c.force.cross(&nf).norm() > 0.0, "friction acts");
        // Action = reaction: nodal forces sum to −F and their moment about
        // any point equals that of −F at the contact point; with the
        // particle's torque the total moment vanishes (round-off).
        let sum: V3 = c.nodal().iter().map(|(_, f)| f).sum();
        assert!((sum + c.force).norm() < 1e-14 * c.force.norm());
        let o = V3::new(0.3, -2.0, 1.0);
        let moment: V3 = c
            .nodal()
            .iter()
            .map(|(k, f)| (x[*k as usize] - o).cross(f))
            .sum();
        let total = moment + (centre - o).cross(&c.force) + c.torque;
        assert!(total.norm() < 1e-12 * c.force.norm(), "{}", total.norm());
    }
}
