//! The energy-growth guard counts gravity work as input: 200 grains
//! released from rest in a box (initial energy 0: everything the books
//! hold comes from gravity) settle without an "energy grew" warning, while
//! the same column at 3.3 × the stable step, which does create energy,
//! still warns.

mod common;
use common::*;
use soilpen_core::Simulation;

/// Sand grains under gravity in a narrow open box of stiff wall material.
fn column() -> String {
    r#"[simulation]
duration = 0.03
dt = "auto"
gravity = [0.0, 0.0, -9.81]
threads = 1

"#
    .to_string()
        + &material("sand", 1.0e8, 0.3, 2650.0)
        + &material("wall", 2.0e11, 0.3, 7850.0)
        + &with_rolling(&hertz_mindlin("sand", "sand", 0.5, 0.5), 0.1, None)
        + &hertz_mindlin("sand", "wall", 0.5, 0.5)
        + &open_box([0.014, 0.014, 0.06], "wall")
}

/// The column at `dt_safety`, run for 0.03 s (fall and settling): its
/// warnings, the energy report and the initial energy.
fn settle(dt_safety: f64) -> (Vec<String>, soilpen_core::EnergyReport, f64) {
    let mut s = scene_from(&column());
    s.simulation.dt_safety = dt_safety;
    fill_lattice(
        &mut s,
        "sand",
        1e-3,
        2.6e-3,
        // 0.2 mm clear of the walls: the jitter never pushes a grain into one.
        [2e-4; 3],
        [0.014, 0.014, 0.0212],
        1e-4,
        0.0,
        200,
        3,
    );
    let mut sim = Simulation::new(&s, std::path::Path::new(".")).unwrap();
    let e0 = sim.energy().stored();
    let steps = (0.03 / sim.dt()).ceil() as u64;
    // In pieces, so the fall itself (kinetic energy from gravity) is seen.
    let mut peak_kinetic = 0.0f64;
    for _ in 0..30 {
        sim.step(steps / 30).unwrap();
        peak_kinetic = peak_kinetic.max(sim.energy().kinetic);
    }
    let e = sim.energy();
    println!(
        "dt_safety {dt_safety}: E0 {e0:.3e} J, gravity work {:.3e} J, peak kinetic {peak_kinetic:.3e} J, dissipated {:.3e} J, balance {:.3e} J; warnings {:?}",
        e.gravity_work,
        e.dissipated(),
        e.balance,
        sim.warnings()
    );
    assert!(
        peak_kinetic > 0.1 * e.gravity_work,
        "the grains fell: {peak_kinetic}"
    );
    (sim.warnings().to_vec(), e, e0)
}

fn grew(warnings: &[String]) -> bool {
    warnings.iter().any(|w| w.contains("energy grew"))
}

#[test]
fn a_column_settling_from_rest_does_not_warn_of_energy_growth() {
    let (warnings, e, e0) = settle(0.2);
    // Nothing stored at the start: all the energy is gravity's input.
    assert!(e0 == 0.0 && e.gravity_work > 0.0, "{e0} {e:?}");
    assert!(!grew(&warnings), "{warnings:?}");
    // And the books close to 1 % on the summary's scale (gravity work +
    // dissipated here; measured 0.77 %).
    let err = soilpen_core::output::summary::balance_error(&e, e0);
    assert!(err < 0.01, "{err} {e:?}");
}

#[test]
fn the_same_column_at_three_times_the_stable_step_still_warns() {
    // dt_safety 1: 3.3 × the stable limit (0.3 × Rayleigh), taken with a
    // warning; the contacts then create energy, and the guard says so.
    let (warnings, _, _) = settle(1.0);
    assert!(
        warnings
            .iter()
            .any(|w| w.contains("above") || w.contains("stable limit")),
        "{warnings:?}"
    );
    assert!(grew(&warnings), "{warnings:?}");
}
