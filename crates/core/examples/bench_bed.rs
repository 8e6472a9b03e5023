//! Benchmark of issue 3: a settled bed of ~50,000 spheres, 1000 steps of
//! Hertz–Mindlin with friction, on 1 and 2 threads.
//!
//! `cargo run --release -p soilpen-core --example bench_bed [-- STEPS] [--poly] [--threads 1,2]`
//! First makes `cases/bench/generated/bed_50k.csv` if it is missing: a cubic
//! lattice with jitter in the 80 × 80 mm box, dropped and settled under
//! gravity (dt = 5e-6 s, 0.2 s). `--poly` runs `bed_poly.toml` instead:
//! 50,000 spheres with radii uniform in 0.5–1.5 mm (ratio 3), placed at
//! random without overlap and settled the same way (0.2 s, dt = 3.5e-6 s),
//! cached in `generated/bed_poly.csv`. Reports particle-steps per second (wall clock,
//! and per CPU-second of the process, less sensitive to a loaded machine)
//! and bytes per particle.
//!
//! `--skin S` overrides `simulation.skin`; `--shake V` adds random velocity
//! components uniform in ±V m/s to the settled bed (a dynamic scene, written
//! to `generated/*.shake.csv`); `--digest` prints a hash of the final state.
//! On more than one thread a line `per pass:` before the rates says where
//! the contact passes' time went ([`PassTiming`]): the busiest and the
//! mean thread's range (their ratio: the load imbalance), the pass's start
//! and join beyond the busiest range, and the openings after the pass.

use soilpen_core::contact::PassTiming;
use soilpen_core::scene::{write_particle_csv, CsvParticle, Scene, TimeStepSpec};
use soilpen_core::Simulation;
use std::path::{Path, PathBuf};
use std::time::Instant;

fn bench_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../cases/bench")
}

fn lcg(state: &mut u64) -> f64 {
    *state = state
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    (*state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
}

/// Monodisperse start: a jittered cubic lattice, 2.1 mm apart.
fn lattice(n: usize) -> Vec<CsvParticle> {
    let (r, a, side): (f64, f64, f64) = (1.0e-3, 2.1e-3, 0.08);
    let per_row = ((side - 2.0 * r) / a).floor() as usize + 1;
    let mut rng = 42u64;
    let mut particles = Vec::with_capacity(n);
    'fill: for iz in 0.. {
        for iy in 0..per_row {
            for ix in 0..per_row {
                if particles.len() == n {
                    break 'fill;
                }
                particles.push(CsvParticle {
                    position: [
                        r + 0.05e-3 + ix as f64 * a + 0.08e-3 * lcg(&mut rng),
                        r + 0.05e-3 + iy as f64 * a + 0.08e-3 * lcg(&mut rng),
                        r + 0.05e-3 + iz as f64 * a,
                    ],
                    velocity: [0.05 * lcg(&mut rng), 0.05 * lcg(&mut rng), 0.0],
                    radius: r,
                });
            }
        }
    }
    particles
}

/// Polydisperse start: radii uniform in 0.5–1.5 mm placed at random, without
/// overlap (0.05 mm apart at least), layer by layer from the floor up.
fn random_poly(n: usize) -> Vec<CsvParticle> {
    let (r_lo, r_hi, side, gap) = (0.5e-3, 1.5e-3, 0.08, 0.05e-3);
    let h = 2.0 * r_hi + gap; // grid cell: one cell holds at most one centre
    let mut grid: std::collections::HashMap<(i64, i64, i64), Vec<usize>> = Default::default();
    let key = |x: &[f64; 3]| {
        (
            (x[0] / h).floor() as i64,
            (x[1] / h).floor() as i64,
            (x[2] / h).floor() as i64,
        )
    };
    let mut rng = 7u64;
    let mut out: Vec<CsvParticle> = Vec::with_capacity(n);
    let mut z_top = 4.0 * r_hi;
    let mut misses = 0;
    while out.len() < n {
        let r = r_lo + (r_hi - r_lo) * (lcg(&mut rng) + 0.5);
        let m = r + gap;
        let x = [
            m + (side - 2.0 * m) * (lcg(&mut rng) + 0.5),
            m + (side - 2.0 * m) * (lcg(&mut rng) + 0.5),
            m + (z_top - m) * (lcg(&mut rng) + 0.5),
        ];
        let k = key(&x);
        let mut free = true;
        'near: for dz in -1..=1 {
            for dy in -1..=1 {
                for dx in -1..=1 {
                    for &q in grid
                        .get(&(k.0 + dx, k.1 + dy, k.2 + dz))
                        .into_iter()
                        .flatten()
                    {
                        let p = &out[q];
                        let d2: f64 = (0..3).map(|a| (p.position[a] - x[a]).powi(2)).sum();
                        if d2 < (p.radius + r + gap).powi(2) {
                            free = false;
                            break 'near;
                        }
                    }
                }
            }
        }
        if free {
            grid.entry(k).or_default().push(out.len());
            out.push(CsvParticle {
                position: x,
                velocity: [0.0; 3],
                radius: r,
            });
            misses = 0;
        } else {
            misses += 1;
            if misses > 200 {
                z_top += 0.5 * r_hi; // this height is full enough: grow upwards
                misses = 0;
            }
        }
    }
    out
}

fn make_bed(case: &Case) -> Result<(), Box<dyn std::error::Error>> {
    let csv = case.csv();
    let particles = if case.poly {
        random_poly(50_000)
    } else {
        lattice(50_000)
    };
    std::fs::create_dir_all(csv.parent().unwrap_or(Path::new(".")))?;
    let lattice = csv.with_extension("lattice.csv");
    std::fs::write(&lattice, write_particle_csv(&particles))?;
    let mut scene = Scene::from_toml_file(&case.toml())?;
    scene.particle_files[0].path = lattice.clone();
    // The polydisperse bed starts as a taller heap: its grains reach about
    // 2.2 m/s, and at that speed the engine refuses 5e-6 s for its smallest
    // grains (limit 3.7e-6 s).
    let dt = if case.poly { 3.5e-6 } else { 5.0e-6 };
    scene.simulation.dt = TimeStepSpec::Fixed(dt);
    scene.simulation.threads = 0;
    let mut sim = Simulation::new(&scene, &bench_dir())?;
    let t0 = Instant::now();
    let steps = (0.2 / sim.dt()) as u64;
    for k in 0..10 {
        sim.step(steps / 10)?;
        let e = sim.energy();
        eprintln!(
            "settling {}/10: t = {:.4} s, kinetic {:.3e} J, contacts {}, {:.0} s",
            k + 1,
            sim.time(),
            e.kinetic,
            sim.contact_count(),
            t0.elapsed().as_secs_f64()
        );
    }
    let out: Vec<CsvParticle> = sim
        .positions()
        .iter()
        .zip(sim.velocities())
        .zip(sim.radii())
        .map(|((x, v), r)| CsvParticle {
            position: *x,
            velocity: v,
            radius: r,
        })
        .collect();
    std::fs::write(&csv, write_particle_csv(&out))?;
    std::fs::remove_file(lattice)?;
    Ok(())
}

/// Which bed: the monodisperse 50k case or the polydisperse one.
struct Case {
    poly: bool,
}

impl Case {
    fn toml(&self) -> PathBuf {
        bench_dir().join(if self.poly {
            "bed_poly.toml"
        } else {
            "bed_50k.toml"
        })
    }
    fn csv(&self) -> PathBuf {
        bench_dir().join(if self.poly {
            "generated/bed_poly.csv"
        } else {
            "generated/bed_50k.csv"
        })
    }
}

/// FNV-1a hash of the bits of positions, velocities, angular velocities and
/// energies: equal digests mean bit-identical states.
fn digest(sim: &Simulation) -> u64 {
    let mut h = 0xcbf29ce484222325u64;
    let mut eat = |x: f64| {
        for b in x.to_bits().to_le_bytes() {
            h = (h ^ b as u64).wrapping_mul(0x100000001b3);
        }
    };
    for v in [sim.positions(), sim.velocities(), sim.angular_velocities()] {
        v.iter().flatten().for_each(|&x| eat(x));
    }
    let e = sim.energy();
    for x in [
        e.kinetic,
        e.rotational,
        e.elastic,
        e.damping,
        e.friction,
        e.balance,
    ] {
        eat(x);
    }
    h
}

/// CPU time of the whole process so far \[s\] (Linux; `None` elsewhere).
fn cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    let rest = &stat[stat.rfind(')')? + 2..];
    let f: Vec<&str> = rest.split(' ').collect();
    let ticks: f64 = f.get(11)?.parse::<f64>().ok()? + f.get(12)?.parse::<f64>().ok()?;
    Some(ticks / 100.0)
}

/// Where the timed steps' contact passes on more than one thread spent
/// their time (the difference of the sums `a` before and `b` after), per
/// pass (the openings after it per pass that opens the particles),
/// against the step's `step` seconds: the losses of the scaling.
fn print_pass_timing(a: PassTiming, b: PassTiming, step: f64) {
    let passes = b.passes - a.passes;
    if passes == 0 {
        return;
    }
    let per = |x: f64, y: f64| (x - y) / passes as f64 * 1e3;
    let (busiest, mean) = (per(b.busiest, a.busiest), per(b.mean, a.mean));
    println!(
        "  per pass: busiest thread {busiest:.3} ms, mean {mean:.3} ms (imbalance {:.1} %), \
         start and join {:.3} ms, openings after it {:.3} ms; {passes} passes, step {:.3} ms",
        100.0 * (busiest / mean - 1.0),
        per(b.wall, a.wall) - busiest,
        (b.after - a.after) / (b.openings - a.openings).max(1) as f64 * 1e3,
        step * 1e3
    );
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let steps: u64 = args.iter().find_map(|s| s.parse().ok()).unwrap_or(1000);
    let case = Case {
        poly: args.iter().any(|a| a == "--poly"),
    };
    let thread_counts: Vec<usize> = args
        .iter()
        .position(|a| a == "--threads")
        .and_then(|k| args.get(k + 1))
        .map(|l| l.split(',').filter_map(|t| t.parse().ok()).collect())
        .unwrap_or(vec![1, 2]);
    let csv = case.csv();
    if !csv.exists() {
        eprintln!("making the bed: {}", csv.display());
        make_bed(&case)?;
    }
    let mut base = Scene::from_toml_file(&case.toml())?;
    let value = |name: &str| {
        args.iter()
            .position(|a| a == name)
            .and_then(|k| args.get(k + 1))
            .and_then(|v| v.parse::<f64>().ok())
    };
    if let Some(skin) = value("--skin") {
        base.simulation.skin = skin;
    }
    if let Some(v) = value("--shake") {
        let mut rng = 99u64;
        let mut bed = soilpen_core::scene::read_particle_csv(&csv)?;
        for p in &mut bed {
            for a in 0..3 {
                p.velocity[a] += 2.0 * v * lcg(&mut rng);
            }
        }
        let shaken = csv.with_extension("shake.csv");
        std::fs::write(&shaken, write_particle_csv(&bed))?;
        base.particle_files[0].path = shaken;
    }
    let mut rates = Vec::new();
    for &threads in &thread_counts {
        let mut scene = base.clone();
        scene.simulation.threads = threads;
        let mut sim = Simulation::new(&scene, &bench_dir())?;
        sim.step(20)?; // warm caches and the pool
        let rebuilds = sim.rebuild_count();
        let timing0 = sim.pass_timing();
        let (t0, c0) = (Instant::now(), cpu_seconds());
        sim.step(steps)?;
        let wall = t0.elapsed().as_secs_f64();
        print_pass_timing(timing0, sim.pass_timing(), wall / steps as f64);
        let cpu = cpu_seconds().zip(c0).map(|(a, b)| a - b);
        let n = sim.particle_count();
        let rate = n as f64 * steps as f64 / wall;
        rates.push(rate);
        let per_cpu = cpu.map_or(String::new(), |c| {
            format!(
                " ({:.3} M per CPU-second)",
                n as f64 * steps as f64 / c / 1e6
            )
        });
        if args.iter().any(|a| a == "--digest") {
            println!("  state digest: {:016x}", digest(&sim));
        }
        println!(
            "{threads} thread(s): {n} particles, {steps} steps in {wall:.2} s = {:.3} M particle-steps/s{per_cpu}; \
             {:.2} contacts/particle, {} rebuilds ({} in all), {:.0} bytes/particle, kinetic {:.3e} J",
            rate / 1e6,
            sim.contact_count() as f64 / n as f64,
            sim.rebuild_count() - rebuilds,
            sim.rebuild_count(),
            sim.bytes_per_particle(),
            sim.energy().kinetic
        );
    }
    if rates.len() == 2 {
        println!(
            "{}-thread speed-up: {:.2}",
            thread_counts[1],
            rates[1] / rates[0]
        );
    }
    Ok(())
}
