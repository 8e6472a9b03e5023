//! With a projectile, the same scene on 1 and 2 threads gives bit-identical
//! particle and projectile state (friction, rolling spring, damping, walls,
//! re-sorting, particle and candidate rebuilds, a spinning ogive nose).

mod common;
use common::*;
use soilpen_core::Simulation;

struct Run {
    particles: Vec<[u64; 3]>,
    projectile: Vec<u64>,
    trajectory: Vec<u64>,
    rebuilds: u64,
    contacts: usize,
}

fn bits(v: &[[f64; 3]]) -> Vec<[u64; 3]> {
    v.iter().map(|x| x.map(f64::to_bits)).collect()
}

/// Friction, spring–dashpot rolling, box walls and a spinning ogive-nosed
/// cylinder (the grains are added by [`run`]).
fn scene_text() -> String {
    simulation(1.0, Some(1.0e-6), None, 1)
        + &rolling_sand_in_steel_box(Some(0.05))
        + r#"[projectile]
material = "steel"
shape = "cylinder"
diameter = 0.01
length = 0.02
nose = "ogive"
crh = 2.0
position = [0.0151, 0.0148, 0.037]
velocity = [0.3, 0.2, -10.0]
angular_velocity = [0.0, 0.0, 500.0]
"#
}

fn run(threads: usize) -> Run {
    let mut s = scene_from(&scene_text());
    s.simulation.threads = threads;
    fill_jostled_box(&mut s, 2000);
    let mut sim = Simulation::new(&s, std::path::Path::new(".")).unwrap();
    sim.set_trajectory_interval(1e-5).unwrap();
    assert_eq!(sim.threads(), threads);
    let mut contacts = 0;
    for _ in 0..20 {
        sim.step(50).unwrap();
        contacts = contacts.max(sim.contact_count());
    }
    let st = sim.projectile_state().unwrap();
    let b = &st.body;
    let q = b.orientation.coords;
    let mut projectile: Vec<u64> = [
        b.position,
        b.velocity,
        b.angular_momentum,
        st.force,
        st.torque,
    ]
    .iter()
    .flat_map(|v| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>())
    .collect();
    projectile.extend(q.iter().map(|x| x.to_bits()));
    for (id, t, r, m, n) in st.history() {
        projectile.push(id as u64);
        projectile.push(n.to_bits());
        projectile.extend(
            t.iter()
                .chain(r.iter())
                .chain(m.iter())
                .map(|x| x.to_bits()),
        );
    }
    let trajectory = sim
        .projectile_trajectory()
        .iter()
        .flat_map(|s| {
            [s.time]
                .into_iter()
                .chain(s.position)
                .chain(s.velocity)
                .chain(s.force)
                .map(f64::to_bits)
                .collect::<Vec<_>>()
        })
        .collect();
    let mut particles = bits(&sim.positions());
    particles.extend(bits(&sim.velocities()));
    particles.extend(bits(&sim.angular_velocities()));
    let e = sim.energy();
    particles.push([e.kinetic, e.projectile_kinetic, e.friction].map(f64::to_bits));
    Run {
        particles,
        projectile,
        trajectory,
        rebuilds: sim.rebuild_count(),
        contacts,
    }
}

#[test]
fn one_and_two_threads_are_bit_identical_with_a_projectile() {
    let a = run(1);
    let b = run(2);
    println!(
        "rebuilds {}, max contacts {}, projectile history entries {}, trajectory samples {}",
        a.rebuilds,
        a.contacts,
        (a.projectile.len() - 19) / 7,
        a.trajectory.len() / 10
    );
    assert!(a.rebuilds > 1 && a.contacts > 0);
    assert!(
        a.projectile.len() > 19,
        "the projectile has contacts with history"
    );
    assert_eq!(a.rebuilds, b.rebuilds);
    assert!(a.particles == b.particles, "particle state differs");
    assert!(a.projectile == b.projectile, "projectile state differs");
    assert!(a.trajectory == b.trajectory, "trajectory differs");
}
