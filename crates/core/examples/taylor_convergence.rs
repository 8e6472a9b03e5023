//! Mesh study of the Taylor rod of `tests/fe_plastic.rs` (copper, L0 = 32.4
//! mm, D = 6.4 mm, 227 m/s onto a rigid wall; published final length
//! 21.4–21.7 mm): final length, peak plastic strain and hourglass share per
//! element size and hourglass form/coefficient, for docs/fe_projectile.md.
//!
//! `cargo run --release -p soilpen-core --example taylor_convergence -- H[,H...] [KAPPA] [viscous]`
//! (H in mm; KAPPA default 0.1, stiffness form). One thread, one line per mesh.

use soilpen_core::contact::V3;
use soilpen_core::projectile::fe::mesher::mesh_shape;
use soilpen_core::projectile::fe::{
    FeBody, FeMaterial, FeWall, Hardening, HourglassControl, HourglassForm,
};
use soilpen_core::projectile::{Nose, Shape};
use soilpen_core::walls::WallFace;
use std::time::Instant;

fn taylor(h: f64, hourglass: HourglassControl) -> String {
    let (l0, d, v0) = (0.0324, 0.0064, 227.0);
    let hard = Hardening::Linear {
        yield_stress: 400e6,
        modulus: 100e6,
    };
    let mat = FeMaterial::new(117e9, 0.35, 8930.0, Some(hard)).expect("material");
    let shape = Shape::cylinder(d, l0, Nose::Flat).expect("shape");
    let mesh = mesh_shape(&shape, h).expect("mesh");
    let ne = mesh.elements.len();
    let mut body = FeBody::new(mesh, mat, hourglass).expect("body");
    body.set_velocity_field(|_| V3::new(0.0, 0.0, -v0));
    let wall = [FeWall {
        face: WallFace::Plane {
            point: V3::zeros(),
            normal: V3::z(),
        },
        friction: 0.0,
        wall: 0,
    }];
    let clock = Instant::now();
    let mut t = 0.0;
    // Until the rod has stopped and sprung back: 150 µs (the centre of mass
    // turns round at ~80 µs), so the length is the unloaded one.
    let mut turned = None;
    while t < 1.5e-4 {
        let dt = 0.8 * body.stable_dt().0;
        body.step(dt, &V3::zeros(), &wall, &mut [V3::zeros()])
            .expect("step");
        t += dt;
        if turned.is_none() && body.centre_of_mass_velocity().z >= 0.0 {
            turned = Some((t, extent(&body).0, extent(&body).1));
        }
    }
    let (t_turn, l_turn, foot_turn) = turned.unwrap_or((f64::NAN, f64::NAN, f64::NAN));
    let e = body.energy();
    let (length, foot) = extent(&body);
    format!(
        "h {:.3} mm, {ne} elements: at turn-round (t {:.1} us) L {:.3} mm, foot radius {:.3} mm; at 150 us L {:.3} mm, foot radius {:.3} mm; max eps_p {:.3}, hourglass/internal {:.4}, wall {:.1} s",
        h * 1e3,
        t_turn * 1e6,
        l_turn * 1e3,
        foot_turn * 1e3,
        length * 1e3,
        foot * 1e3,
        body.max_plastic_strain(),
        e.hourglass / e.internal,
        clock.elapsed().as_secs_f64()
    )
}

/// Length (highest minus lowest node: the rod may have left the wall) and
/// the radius of its lowest node layer (the mushroom's foot) \[m\].
fn extent(body: &FeBody) -> (f64, f64) {
    let x = body.positions();
    let lo = x.iter().fold(f64::INFINITY, |m, x| m.min(x.z));
    let hi = x.iter().fold(f64::NEG_INFINITY, |m, x| m.max(x.z));
    let foot = x
        .iter()
        .filter(|x| x.z < lo + 1e-5)
        .fold(0.0f64, |m, x| m.max((x.x * x.x + x.y * x.y).sqrt()));
    (hi - lo, foot)
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let hs: Vec<f64> = args
        .first()
        .map(|s| s.split(',').filter_map(|h| h.parse::<f64>().ok()).collect())
        .unwrap_or_else(|| vec![1.26, 0.84]);
    let kappa = args.get(1).and_then(|k| k.parse().ok()).unwrap_or(0.1);
    let form = if args.get(2).is_some_and(|f| f == "viscous") {
        HourglassForm::Viscous
    } else {
        HourglassForm::Stiffness
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("thread pool");
    pool.install(|| {
        for h in hs {
            let hg = HourglassControl {
                form,
                coefficient: kappa,
            };
            println!("kappa {kappa} {form:?}: {}", taylor(h * 1e-3, hg));
        }
    });
}
