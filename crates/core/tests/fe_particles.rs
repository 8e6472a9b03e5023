//! The deformable projectile coupled to particles: a grain striking an FE
//! block against Hertz with the combined stiffness, action = reaction on
//! the nodes at every step, thread-count independence, the energy books
//! of a small bed struck by an FE sphere, its checkpoint resumed bit for
//! bit, and the tunnelling warning on both sides of its threshold.

mod common;
use common::*;
use soilpen_core::checkpoint::CheckpointFile;
use soilpen_core::scene::Scene;
use soilpen_core::Simulation;
use std::path::Path;

/// Grain and body materials (density 2500 kg/m³) with the grain–grain and
/// grain–body Hertz–Mindlin laws.
fn materials(e_grain: f64, e_body: f64, restitution: f64, friction: f64) -> String {
    "\n".to_string()
        + &material("grain", e_grain, 0.3, 2500.0)
        + &material("body", e_body, 0.3, 2500.0)
        + &hertz_mindlin("grain", "grain", restitution, friction)
        + &hertz_mindlin("grain", "body", restitution, friction)
}

fn particle(x: [f64; 3], v: [f64; 3], r: f64) -> String {
    format!(
        "[[particles]]\nposition = [{:e}, {:e}, {:e}]\nvelocity = [{:e}, {:e}, {:e}]\nradius = {r:e}\nmaterial = \"grain\"\n",
        x[0], x[1], x[2], v[0], v[1], v[2]
    )
}

/// One grain (R = 5 mm) at 1 m/s onto the flat face of a resting FE
/// cylinder (30 mm across, 15 mm long) meshed at `h`: the contact time.
fn grain_on_block(e_body: f64, h: f64) -> (f64, f64) {
    let r = 0.005;
    let text = format!(
        "[simulation]\nduration = 1.0\ndt_safety = 0.5\ngravity = [0.0, 0.0, 0.0]\n{}\n{}\n[projectile]\nkind = \"deformable\"\nmaterial = \"body\"\nshape = \"cylinder\"\ndiameter = 0.03\nlength = 0.015\nnose = \"flat\"\nelement_size = {h:e}\nposition = [0.0, 0.0, -0.0075]\nvelocity = [0.0, 0.0, 0.0]\naxis = [0.0, 0.0, 1.0]\n",
        materials(1.0e8, e_body, 1.0, 0.0),
        particle([0.0, 0.0, r + 1e-4], [0.0, 0.0, -1.0], r)
    );
    let s = Scene::from_toml_str(&text, None).unwrap();
    let mut sim = Simulation::new(&s, Path::new(".")).unwrap();
    let (mut t0, mut t1) = (None, None);
    while t1.is_none() && sim.time() < 5e-3 {
        sim.step(1).unwrap();
        let touching = sim.contact_count() > 0;
        match (t0, touching) {
            (None, true) => t0 = Some(sim.time() - 0.5 * sim.dt()),
            (Some(_), false) => t1 = Some(sim.time() - 0.5 * sim.dt()),
            _ => {}
        }
    }
    let tc = t1.unwrap() - t0.unwrap();
    (tc, sim.velocities()[0][2])
}

#[test]
fn a_grain_on_an_fe_block_converges_to_hertz_with_the_combined_stiffness() {
    let r = 0.005f64;
    let m = 2500.0 * 4.0 / 3.0 * std::f64::consts::PI * r.powi(3);
    let m_b = 2500.0 * std::f64::consts::PI * 0.015f64.powi(2) * 0.015;
    let m_star = m * m_b / (m + m_b);
    let c = (1.0 - 0.09) / 1.0e8;
    let tc = |e_body: f64| {
        let e_star = 1.0 / (c + (1.0 - 0.09) / e_body);
        2.8683 * (m_star * m_star / (r * e_star * e_star * 1.0)).powf(0.2)
    };
    let run = |e_body: f64, h: f64| {
        let (t, v_out) = grain_on_block(e_body, h);
        let err = t / tc(e_body) - 1.0;
        println!(
            "E_b/E_p = {:.0}, h = {h:e}: contact time {t:.4e} s, Hertz combined {:.4e} s ({:+.2} %), particle alone {:.4e} s; rebound {v_out:.4} m/s",
            e_body / 1e8,
            tc(e_body),
            100.0 * err,
            tc(f64::INFINITY)
        );
        // Restitution 1: the grain rebounds at 0.88–0.91 m/s, the rest
        // ringing in the block (m_b = 8 m): it must not gain energy.
        assert!(v_out > 0.85 && v_out < 1.0, "{v_out}");
        err
    };
    // E_b = E_p: the body holds half the compliance (the combined Hertz
    // time is 2^(2/5) = 1.32 times the grain's alone), a strong test of the
    // FE surface's compliance. The contact radius a ≈ 1.2–1.5 mm; at h = 5,
    // 2.5, 1.25 mm the displacement FE is stiffer than the half-space and
    // converges from below, about linearly in h: measured −15.9, −8.4,
    // −4.8 % (differences 7.5, 3.7 %: order 1.0; Richardson's limit −1.2 %).
    let e: Vec<f64> = [0.005, 0.0025, 0.00125]
        .iter()
        .map(|&h| run(1.0e8, h))
        .collect();
    assert!(e.iter().all(|&e| e < 0.0), "from below: {e:?}");
    // Each halving of h at least 1.6 times closer (first order: 2).
    assert!(e[0] / e[1] > 1.6 && e[1] / e[2] > 1.6, "{e:?}");
    // Richardson with the observed order: the limit within 2 % of Hertz
    // (the rest: steps of dt ≈ 1e-6 s on each end of a 4.6e-4 s contact,
    // the block's finite size, the patch quadrature).
    let p = ((e[1] - e[0]) / (e[2] - e[1])).log2();
    let limit = e[2] + (e[2] - e[1]) / (2f64.powf(p) - 1.0);
    println!(
        "observed order {p:.2}, Richardson limit {:+.2} %",
        100.0 * limit
    );
    assert!(limit.abs() < 0.02, "{limit}");
    // A stiff body (E_b = 100 E_p, steel against a soft grain): its share
    // of the contact time is 0.4 %, so even the coarse mesh, stiffer than
    // the body (as above, −16 % × the share), is within 1 % (measured
    // −0.54 % at h = 5 mm).
    assert!(run(1.0e10, 0.005).abs() < 0.01);
}

/// A cluster of 196 grains (r = 2 mm, 7 × 7 × 4, at rest, no gravity, no
/// walls) struck at 5 m/s by an FE sphere of 10 mm meshed at 2.5 mm.
fn struck_cluster(threads: usize) -> Simulation {
    let (r, a) = (0.002, 0.00405);
    let mut parts = String::new();
    for k in 0..4 {
        for j in 0..7 {
            for i in 0..7 {
                let x = [(i as f64 - 3.0) * a, (j as f64 - 3.0) * a, r + k as f64 * a];
                parts.push_str(&particle(x, [0.0; 3], r));
            }
        }
    }
    let top = r + 3.0 * a + r;
    let text = format!(
        "[simulation]\nduration = 1.0\ndt_safety = 0.5\ngravity = [0.0, 0.0, 0.0]\nthreads = {threads}\n{}\n{parts}\n[projectile]\nkind = \"deformable\"\nmaterial = \"body\"\nshape = \"sphere\"\ndiameter = 0.01\nelement_size = 0.0025\nposition = [0.001, 0.0005, {:e}]\nvelocity = [0.0, 0.0, -5.0]\n",
        materials(1.0e8, 1.0e9, 0.5, 0.3),
        top + 0.005 + 5e-4
    );
    let s = Scene::from_toml_str(&text, None).unwrap();
    Simulation::new(&s, Path::new(".")).unwrap()
}

#[test]
fn nodal_forces_balance_the_particles_every_step_and_books_close() {
    let mut sim = struck_cluster(2);
    let e0 = sim.energy();
    let (mut worst_f, mut worst_m, mut worst_e) = (0.0f64, 0.0f64, 0.0f64);
    let (mut touching_steps, mut peak) = (0, 0.0f64);
    let steps = (1.5e-3 / sim.dt()) as u64;
    for n in 0..steps {
        sim.step(1).unwrap();
        let d = sim.deformable().unwrap();
        let (f, m) = d.coupling().unwrap().totals();
        let x = d.body().positions();
        let ext = &d.body().external_force;
        let sum: nalgebra::Vector3<f64> = ext.iter().sum();
        let mom: nalgebra::Vector3<f64> = x.iter().zip(ext).map(|(x, f)| x.cross(f)).sum();
        let scale: f64 = ext.iter().map(|f| f.norm()).sum();
        if scale > 0.0 {
            touching_steps += 1;
            peak = peak.max(f.norm());
            // Round-off of a few hundred additions: 1e-12 of the force
            // magnitudes (times the lever, ~0.03 m, for the moment).
            worst_f = worst_f.max((sum + f).norm() / scale);
            worst_m = worst_m.max((mom + m).norm() / (scale * 0.03));
        }
        if n % 32 == 0 {
            let e = sim.energy();
            let s = e0.stored().max(e.dissipated());
            worst_e = worst_e.max(e.balance.abs() / s);
        }
    }
    let e = sim.energy();
    println!(
        "{steps} steps of {:.3e} s ({}); {touching_steps} steps with contacts, peak {peak:.3e} N; worst |ΣF_nodes + F_p|/Σ|F| {worst_f:.2e}, moment {worst_m:.2e}; grains kinetic {:.3e} J, FE kinetic {:.3e} J, internal {:.3e} J, dissipated {:.3e} J of {:.3e} J; worst relative balance {worst_e:.3e}; warnings {:?}",
        sim.dt(),
        sim.dt_reason(),
        e.kinetic + e.rotational,
        e.projectile_kinetic,
        e.internal,
        e.dissipated(),
        e0.stored(),
        sim.warnings()
    );
    assert!(touching_steps > 50, "the sphere hit the grains");
    assert!(e.kinetic > 0.05 * e0.stored(), "the grains were set moving");
    assert!(e.internal > 0.0 && e.friction > 0.0 && e.damping > 0.0);
    assert!(worst_f < 1e-12, "{worst_f}");
    assert!(worst_m < 1e-12, "{worst_m}");
    // Damped contacts with friction booked as the rigid projectile's
    // (O(dt²)-centred velocities; 2.6e-3 there at dt_safety 0.1): measured
    // 1.3e-3 here; 5e-3.
    assert!(worst_e < 5e-3, "{worst_e}");
}

/// Every bit of the particles, the FE nodes and the books.
fn bits(s: &Simulation) -> Vec<u64> {
    let mut v: Vec<u64> = Vec::new();
    for x in s
        .positions()
        .iter()
        .chain(&s.velocities())
        .chain(&s.angular_velocities())
    {
        v.extend(x.iter().map(|c| c.to_bits()));
    }
    for x in s
        .projectile_nodes()
        .unwrap()
        .iter()
        .chain(&s.projectile_node_velocities().unwrap())
    {
        v.extend(x.iter().map(|c| c.to_bits()));
    }
    v.extend(
        s.projectile_plastic_strain()
            .unwrap()
            .iter()
            .map(|e| e.to_bits()),
    );
    let e = s.energy();
    v.extend(
        [
            e.balance,
            e.friction,
            e.damping,
            e.rolling,
            e.elastic,
            e.internal,
            e.hourglass,
        ]
        .map(f64::to_bits),
    );
    v.extend([s.step_count(), s.rebuild_count(), s.contact_count() as u64]);
    v
}

#[test]
fn one_and_two_threads_give_the_same_bits() {
    let (mut a, mut b) = (struck_cluster(1), struck_cluster(2));
    let steps = (1.0e-3 / a.dt()) as u64;
    a.step(steps).unwrap();
    b.step(steps).unwrap();
    assert!(a.contact_count() > 0);
    assert_eq!(bits(&a), bits(&b));
}

#[test]
fn a_checkpoint_of_a_coupled_scene_resumes_bit_for_bit() {
    // The reference is the uninterrupted run: a candidate, a tangential
    // spring, a node's contact force or the build reference missing from
    // the checkpoint changes some later bit.
    let mut whole = struck_cluster(1);
    let steps = (1.0e-3 / whole.dt()) as u64;
    whole.step(steps).unwrap();
    // Mid-impact (the sphere touches the grains from ~0.1 ms on).
    let k = (3.0e-4 / whole.dt()) as u64;
    let mut first = struck_cluster(1);
    first.step(k).unwrap();
    let at_k = first.deformable().unwrap().coupling().unwrap().candidates();
    assert!(
        at_k.iter().any(|c| c.hist_t.norm() > 0.0),
        "sliding contacts with the surface at the checkpoint"
    );
    let (at_k, rebuilds) = (at_k.to_vec(), first.rebuild_count());
    let bytes = first.checkpoint().unwrap().to_bytes();
    let back = CheckpointFile::from_bytes(&bytes, Path::new("mem")).unwrap();
    // Restored into a fresh simulation on two threads.
    let mut second = struck_cluster(2);
    second.restore(&back, Path::new("mem")).unwrap();
    assert!(
        second.checkpoint().unwrap().to_bytes() == bytes,
        "the restored state checkpoints to the same bytes"
    );
    second.step(steps - k).unwrap();
    assert!(
        second.rebuild_count() > rebuilds,
        "a rebuild after the restore"
    );
    let at_end = second
        .deformable()
        .unwrap()
        .coupling()
        .unwrap()
        .candidates();
    assert!(
        at_end != &at_k[..],
        "the candidates were rebuilt after the restore"
    );
    assert!(bits(&whole) == bits(&second), "state differs");
    assert_eq!(whole.warnings(), second.warnings());
}

/// A grain (r = 1 mm) at rest beside the path of a soft FE cylinder (30 mm
/// across, 15 mm long) flying past it along −z at 250 m/s, 1.75 mm from its
/// side (no contact: the gap exceeds r), with the fixed step `dt`. The
/// skin is r, so the grain is a surface candidate within `r + 1.5 r` of the
/// surface. The cylinder's bottom edge starts 10.535 mm above the grain.
fn flyby(dt: f64) -> Simulation {
    let (r, v) = (1.0e-3, 250.0);
    let x = 0.015 + 1.75e-3;
    let z_com = 10.535e-3 + 0.0075;
    let text = format!(
        "[simulation]\nduration = 1.0\ndt = {dt:e}\nskin = 1.0\ngravity = [0.0, 0.0, 0.0]\n\n"
    ) + &material("grain", 1.0e8, 0.3, 2500.0)
        + &material("body", 2.0e6, 0.3, 1000.0)
        + &linear("grain", "grain", 1.0, 1.0e3, 0.0)
        + &linear("grain", "body", 1.0, 1.0e3, 0.0)
        + &format!(
            r#"{}
[projectile]
kind = "deformable"
material = "body"
shape = "cylinder"
diameter = 0.03
length = 0.015
nose = "flat"
element_size = 0.005
position = [0.0, 0.0, {z_com:e}]
velocity = [0.0, 0.0, {:e}]
axis = [0.0, 0.0, -1.0]
"#,
            particle([x, 0.0, 0.0], [0.0; 3], r),
            -v
        );
    let s = Scene::from_toml_str(&text, None).unwrap();
    Simulation::new(&s, Path::new(".")).unwrap()
}

fn tunnelling_warnings(sim: &Simulation) -> Vec<String> {
    let w = sim.warnings().iter();
    w.filter(|w| w.contains("FE projectile surface"))
        .cloned()
        .collect()
}

#[test]
fn a_surface_moving_more_than_a_radius_per_step_is_reported() {
    // 250 m/s × 1e-5 s = 2.5 mm per step relative to the resting grain,
    // more than its radius. The grain becomes a candidate when its centre
    // is within r + 1.5 s = 2.5 mm of the surface: the bottom edge is at
    // z_b = 10.535 − 2.5 n mm, so at step 4 (z_b = 0.535 mm, distance
    // √(1.75² + 0.535²) = 1.83 mm; the side's facets are within 0.2 mm of
    // the circle) and not at step 3 (3.035 mm: distance 3.5 mm).
    let mut sim = flyby(1.0e-5);
    sim.step(3).unwrap();
    assert!(tunnelling_warnings(&sim).is_empty(), "{:?}", sim.warnings());
    sim.step(1).unwrap();
    let w = tunnelling_warnings(&sim);
    assert_eq!(w.len(), 1, "{:?}", sim.warnings());
    // The relative displacement is the rigid translation v dt exactly
    // (grain at rest, no contact: it never touches, the gap exceeds r).
    for part in [
        "particle 0 moved 2.5000e-3 m",
        "at step 4 (t = 4.000000e-5 s)",
        "radius 1.0000e-3 m",
        "reduce dt",
    ] {
        assert!(w[0].contains(part), "{part:?} not in {:?}", w[0]);
    }
    sim.step(20).unwrap();
    assert_eq!(sim.contact_count(), 0, "the grain is never touched");
    assert_eq!(sim.velocities()[0], [0.0; 3]);
}

#[test]
fn a_surface_moving_less_than_a_radius_per_step_is_not_reported() {
    // The same flight at 3e-6 s: 0.75 mm per step, less than r. The body
    // passes the grain entirely (25.5 mm of travel in 40 steps × 0.75 mm).
    let mut sim = flyby(3.0e-6);
    let mut candidate_steps = 0;
    for _ in 0..40 {
        sim.step(1).unwrap();
        let c = sim.deformable().unwrap().coupling().unwrap();
        candidate_steps += usize::from(!c.candidates().is_empty());
    }
    assert!(candidate_steps > 10, "the grain was near the surface");
    assert!(tunnelling_warnings(&sim).is_empty(), "{:?}", sim.warnings());
}
