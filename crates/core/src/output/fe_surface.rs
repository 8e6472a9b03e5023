//! The deformable projectile's surface as a snapshot (`.vtp`): the deformed
//! outer surface of the FE mesh, two triangles per boundary quad, its
//! points the surface nodes (ascending node index) at their current
//! positions. Point data: `velocity` \[m/s\], and per node the largest
//! `plastic_strain` and `von_mises` \[Pa\] of the elements whose boundary
//! faces meet there (so ParaView colours the surface by the elements under it).

use super::vtk::{surface_vtp, PointField};
use super::OutputError;
use crate::projectile::fe::FeBody;

/// The `.vtp` text of `body`'s deformed surface (see the module doc).
pub fn fe_surface_vtp(body: &FeBody) -> Result<String, OutputError> {
    let s = body.surface();
    let (x, v) = (body.positions(), body.velocities());
    let local = |n: u32| s.nodes.binary_search(&n).unwrap_or(usize::MAX);
    let vertices: Vec<[f64; 3]> = s.nodes.iter().map(|&n| x[n as usize].into()).collect();
    let triangles: Vec<[usize; 3]> = s.triangles.iter().map(|t| t.map(local)).collect();
    let velocity: Vec<f64> = s
        .nodes
        .iter()
        .flat_map(|&n| <[f64; 3]>::from(v[n as usize]))
        .collect();
    let (eps, vm) = (body.plastic_strain(), body.von_mises());
    let mut plastic = vec![0.0f64; s.nodes.len()];
    let mut mises = vec![0.0f64; s.nodes.len()];
    for (q, &e) in s.quads.iter().zip(&s.quad_element) {
        for &n in q {
            let k = local(n);
            if let (Some(p), Some(m)) = (plastic.get_mut(k), mises.get_mut(k)) {
                *p = p.max(eps[e as usize]);
                *m = m.max(vm[e as usize]);
            }
        }
    }
    let fields = [
        PointField {
            name: "velocity",
            components: 3,
            values: &velocity,
        },
        PointField {
            name: "plastic_strain",
            components: 1,
            values: &plastic,
        },
        PointField {
            name: "von_mises",
            components: 1,
            values: &mises,
        },
    ];
    surface_vtp(&vertices, &triangles, &fields)
}
