//! How a particle's contact force is spread over the FE surface nodes: a
//! point split on the closest triangle when the Hertz contact radius is
//! small against the facets, else the Hertz pressure over the contact patch.
//!
//! **Why a patch**: a point load on three nodes makes the FE surface's
//! compliance depend on the element size (a point load on a continuum has
//! unbounded displacement): a mesh finer than the contact radius `a` is
//! then softer than the half-space and does not converge to Hertz. Spread
//! as Hertz's pressure `p ∝ √(1 − ρ²/a²)` (`ρ` the distance from the
//! contact point `q`, `a = √(R* δ)`), the load on the nodes converges with
//! the mesh to the distributed load of the Hertz problem.
//!
//! **Weights**: `w_k = ∫ p N_k dA / ∫ p dA` over the candidate triangles
//! within `a` of `q` (`N_k` the triangles' linear shape functions), by the
//! midpoint rule on a regular subdivision of each triangle into `m²`
//! sub-triangles, `m = ⌈4 ℓ/a⌉` (`ℓ` its longest edge: at least four
//! sub-triangles per contact radius). With `a ≤ ℓ₀/8` (`ℓ₀`: the contact
//! triangle's longest edge), the point split (barycentric weights of `q`):
//! a patch that small inside one triangle has the same weights. A patch over
//! more than [`PATCH_NODES`] nodes (`a` above about three element sizes)
//! also falls back to the point split (a jump in the load distribution: keep
//! `a` below that; with 24 nodes the fallback at h = 0.625 mm, a ≈ 1.5 mm
//! tripped the energy-growth guard).
//!
//! **Exactness**: `Σ w_k = 1`, so the nodal forces `−w_k F` sum to `−F`.
//! Their moment is that of `−F` at the weights' centroid `x̄ = Σ w_k x_k`,
//! not at `q` (quadrature, truncation, curvature of the facets): a
//! self-equilibrated couple `g_k = w_k c × (x_k − x̄)` (`Σ g_k = 0`, moment
//! `J c` with `J = Σ w_k (|d_k|² I − d_k d_kᵀ)`) puts the missing moment
//! `(q − x̄) × (−F)` back, so force and moment are conserved to round-off
//! as with the point split. The surface velocity and apparent mass of the
//! contact use the same weights (the force's power-conjugate velocity).

use super::particle_contact::closest_point;
use crate::contact::V3;
use nalgebra::Matrix3;

/// What a contact needs to spread its load over a patch.
#[derive(Debug, Clone, Copy)]
pub struct Patch<'a> {
    /// The surface triangles.
    pub triangles: &'a [[u32; 3]],
    /// The particle's candidate triangles among them.
    pub candidates: &'a [u32],
    /// Contact radius over `√(r δ)`.
    pub scale: f64,
}

/// Most nodes a patch spreads over.
pub const PATCH_NODES: usize = 64;

/// Sub-triangles per contact radius (at least) in the quadrature.
const PER_RADIUS: f64 = 4.0;

/// Largest subdivision of a triangle.
const MAX_SUBDIVISION: usize = 64;

/// A contact's share per node: `weight[..len]` on `node[..len]`, summing to 1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NodeWeights {
    /// Whether a patch (else the point split on one triangle).
    pub patch: bool,
    /// Nodes used.
    pub len: usize,
    /// Node indices.
    pub node: [u32; PATCH_NODES],
    /// Weights (≥ 0, sum 1).
    pub weight: [f64; PATCH_NODES],
}

impl NodeWeights {
    /// The point split on triangle `tri` with barycentric weights `w`.
    pub fn point(tri: [u32; 3], w: [f64; 3]) -> Self {
        let mut s = Self {
            patch: false,
            len: 3,
            node: [0; PATCH_NODES],
            weight: [0.0; PATCH_NODES],
        };
        s.node[..3].copy_from_slice(&tri);
        s.weight[..3].copy_from_slice(&w);
        s
    }

    /// `Σ w_k f(node_k)`.
    pub fn blend(&self, f: &[V3]) -> V3 {
        (0..self.len).fold(V3::zeros(), |a, k| {
            a + f[self.node[k] as usize] * self.weight[k]
        })
    }

    /// `(Σ w_k²/m_k)⁻¹`, the apparent mass of the contact point.
    pub fn apparent_mass(&self, mass: &[f64]) -> f64 {
        let inv: f64 = (0..self.len)
            .map(|k| self.weight[k] * self.weight[k] / mass[self.node[k] as usize])
            .sum();
        1.0 / inv
    }

    fn add(&mut self, n: u32, w: f64) -> bool {
        if let Some(k) = self.node[..self.len].iter().position(|&m| m == n) {
            self.weight[k] += w;
            return true;
        }
        if self.len == PATCH_NODES {
            return false;
        }
        self.node[self.len] = n;
        self.weight[self.len] = w;
        self.len += 1;
        true
    }
}

/// The weights of a contact at `q` (closest point, on triangle `tri` with
/// barycentric `w`) of contact radius `a`, over `candidates` of `triangles`
/// (node positions `x`); see the module notes.
pub fn patch_weights(
    q: &V3,
    a: f64,
    tri: [u32; 3],
    w: [f64; 3],
    triangles: &[[u32; 3]],
    x: &[V3],
    candidates: &[u32],
) -> NodeWeights {
    let point = NodeWeights::point(tri, w);
    let small = longest_edge(tri.map(|k| x[k as usize])) / 8.0;
    if a.is_nan() || a <= small {
        return point;
    }
    let mut out = NodeWeights {
        patch: true,
        len: 0,
        ..point
    };
    let mut total = 0.0;
    for &t in candidates {
        let nodes = triangles[t as usize];
        let [p0, p1, p2] = nodes.map(|k| x[k as usize]);
        if (closest_point(q, &p0, &p1, &p2).point - q).norm_squared() >= a * a {
            continue;
        }
        let m = ((PER_RADIUS * longest_edge([p0, p1, p2]) / a).ceil() as usize)
            .clamp(1, MAX_SUBDIVISION);
        let area = 0.5 * (p1 - p0).cross(&(p2 - p0)).norm() / (m * m) as f64;
        let mut acc = [0.0; 3];
        let mut sample = |u: f64, v: f64| {
            let y = p0 + (p1 - p0) * u + (p2 - p0) * v;
            let s = 1.0 - (y - q).norm_squared() / (a * a);
            if s > 0.0 {
                let p = s.sqrt() * area;
                acc[0] += p * (1.0 - u - v);
                acc[1] += p * u;
                acc[2] += p * v;
            }
        };
        let h = 1.0 / m as f64;
        for i in 0..m {
            for j in 0..m - i {
                let (u, v) = (i as f64 * h, j as f64 * h);
                sample(u + h / 3.0, v + h / 3.0);
                if i + j + 1 < m {
                    sample(u + 2.0 * h / 3.0, v + 2.0 * h / 3.0);
                }
            }
        }
        for k in 0..3 {
            if acc[k] > 0.0 {
                if !out.add(nodes[k], acc[k]) {
                    return point;
                }
                total += acc[k];
            }
        }
    }
    if total.is_nan() || total <= 0.0 {
        return point;
    }
    out.weight[..out.len].iter_mut().for_each(|w| *w /= total);
    out
}

fn longest_edge(p: [V3; 3]) -> f64 {
    (0..3)
        .map(|k| (p[(k + 1) % 3] - p[k]).norm())
        .fold(0.0, f64::max)
}

/// The nodal reactions of the force `f` on the particle, contact point `q`,
/// into `out`: `−w_k f`, and for a patch the couple that moves their moment
/// to `q` (module notes); the count, or `None` if that couple cannot be
/// formed (a patch's nodes collinear).
pub fn nodal_reactions(
    weights: &NodeWeights,
    f: &V3,
    q: &V3,
    x: &[V3],
    out: &mut [(u32, V3); PATCH_NODES],
) -> Option<usize> {
    let n = weights.len;
    let xs = |k: usize| x[weights.node[k] as usize];
    for (k, o) in out.iter_mut().enumerate().take(n) {
        *o = (weights.node[k], -f * weights.weight[k]);
    }
    if !weights.patch {
        // q = Σ w_k x_k: the moment is exact already.
        return Some(n);
    }
    let centroid = (0..n).fold(V3::zeros(), |s, k| s + xs(k) * weights.weight[k]);
    // Missing moment: that of −f at q minus that of −f at the centroid.
    let missing = (q - centroid).cross(&(-f));
    let mut j = Matrix3::zeros();
    for k in 0..n {
        let d = xs(k) - centroid;
        j += (Matrix3::identity() * d.norm_squared() - d * d.transpose()) * weights.weight[k];
    }
    let c = j.try_inverse()? * missing;
    for (k, o) in out.iter_mut().enumerate().take(n) {
        o.1 += (c.cross(&(xs(k) - centroid))) * weights.weight[k];
    }
    Some(n)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A flat square grid `n × n` of cells `h` in z = 0 (two triangles per
    /// cell), its nodes and triangles.
    fn grid(n: usize, h: f64) -> (Vec<V3>, Vec<[u32; 3]>) {
        let mut x = Vec::new();
        for j in 0..=n {
            for i in 0..=n {
                x.push(V3::new(i as f64 * h, j as f64 * h, 0.0));
            }
        }
        let id = |i: usize, j: usize| (j * (n + 1) + i) as u32;
        let mut t = Vec::new();
        for j in 0..n {
            for i in 0..n {
                t.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
                t.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
            }
        }
        (x, t)
    }

    fn weights_at(q: V3, a: f64, n: usize, h: f64) -> (NodeWeights, Vec<V3>) {
        let (x, t) = grid(n, h);
        let cands: Vec<u32> = (0..t.len() as u32).collect();
        let (k, tp) =
            super::super::particle_contact::closest_on_surface(&q, &t, &x, &cands).unwrap();
        let w = patch_weights(&tp.point, a, t[k as usize], tp.weights, &t, &x, &cands);
        (w, x)
    }

    #[test]
    fn a_small_patch_is_the_point_split_and_a_large_one_has_hertz_moments() {
        // a = h/10 < ℓ/8 (ℓ = h√2): the point split, weights barycentric.
        let q = V3::new(0.031, 0.047, 0.0);
        let (w, _) = weights_at(q, 0.001, 10, 0.01);
        assert!(!w.patch && w.len == 3);
        // a = 3.3 h on a grid of h = 1 mm: spread over the patch.
        let (n, h, a) = (20, 0.001, 0.0033);
        let q = V3::new(0.0101, 0.0098, 0.0);
        let (w, x) = weights_at(q, a, n, h);
        assert!(w.patch, "{w:?}");
        let ws = &w.weight[..w.len];
        assert!((ws.iter().sum::<f64>() - 1.0).abs() < 1e-14);
        assert!(ws.iter().all(|&w| w >= 0.0));
        // Every loaded node within a + ℓ of q (the triangles meeting the disk).
        let pts: Vec<V3> = (0..w.len).map(|k| x[w.node[k] as usize]).collect();
        assert!(pts.iter().all(|p| (p - q).norm() < a + h * 2f64.sqrt()));
        // First moment: the pressure is centred on q; the midpoint rule on
        // sub-triangles of a/4 and the linear interpolation: 2 % of a.
        let c: V3 = pts.iter().zip(ws).map(|(p, w)| p * *w).sum();
        assert!((c - q).norm() < 0.02 * a, "{:e}", (c - q).norm());
        // Second moment: ∫ p ρ² / ∫ p = 2a²/5 for p ∝ √(1 − ρ²/a²); the
        // nodal interpolation adds Σ N_k |x_k − y|², whose mean over a
        // triangle is Σ edge²/12 = h²/3 here (pressure nearly uniform over
        // one triangle): 3 %.
        let m2: f64 = pts
            .iter()
            .zip(ws)
            .map(|(p, w)| w * (p - q).norm_squared())
            .sum();
        let reference = 0.4 * a * a + h * h / 3.0;
        assert!(
            (m2 / reference - 1.0).abs() < 0.03,
            "{m2:e} vs {reference:e}"
        );
    }

    #[test]
    fn the_couple_restores_the_moment_at_the_contact_point() {
        let (w, x) = weights_at(V3::new(0.0101, 0.0098, 0.0), 0.0033, 20, 0.001);
        // The contact point moved off the weights' centroid on purpose (and
        // off the plane): the couple must still close the moment.
        let q = V3::new(0.0104, 0.0093, 2e-5);
        let f = V3::new(0.3, -0.2, 1.5);
        let mut out = [(0, V3::zeros()); PATCH_NODES];
        let n = nodal_reactions(&w, &f, &q, &x, &mut out).unwrap();
        let sum: V3 = out[..n].iter().map(|(_, g)| g).sum();
        assert!((sum + f).norm() < 1e-14 * f.norm());
        let o = V3::new(-0.1, 0.2, 0.05);
        let moment: V3 = out[..n]
            .iter()
            .map(|(k, g)| (x[*k as usize] - o).cross(g))
            .sum();
        let expected = (q - o).cross(&(-f));
        assert!(
            (moment - expected).norm() < 1e-12 * f.norm() * 0.2,
            "{:e}",
            (moment - expected).norm()
        );
    }
}
