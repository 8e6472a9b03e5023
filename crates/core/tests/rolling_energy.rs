//! Rolling resistance must not create energy: the constant-torque model's
//! anti-chatter cap stops the relative spin within a step and never reverses
//! it (the torque acts on the spins alone, so the cap uses the spin inertia,
//! not the inertia about the contact point).

mod common;
use common::*;

const G: f64 = 9.81;

/// A sphere resting on a frictionless plane at its static Hertz overlap,
/// spinning slowly about a horizontal axis, constant-torque rolling resistance.
fn spinning_sphere(w0: f64) -> soilpen_core::Simulation {
    let r: f64 = 0.005;
    let mut s = scene_from(&soft_steel_on_plane(
        "friction = 0.0\nrolling_friction = 0.5\nrolling_model = \"constant\"",
    ));
    let e = 2.0e9 / (2.0 * (1.0 - 0.09));
    let m = 7800.0 * 4.0 / 3.0 * std::f64::consts::PI * r.powi(3);
    let d = (3.0 * m * G / (4.0 * e * r.sqrt())).powf(2.0 / 3.0);
    s.particles.push(soilpen_core::scene::ParticleSpec {
        position: [0.0, 0.0, r - d],
        velocity: [0.0; 3],
        angular_velocity: [w0, 0.0, 0.0],
        radius: r,
        material: "steel".into(),
    });
    // The step this test was built on, 0.2 × the Rayleigh time, fixed (the
    // auto step now carries restitution 0.3's damping factor, 0.79,
    // `timestep/damping.rs`). At other steps the cap can leave a spin of
    // rounding size whose sign flips (2.7e-20 → −2.7e-20 rad/s, 1e-17 of
    // ω₀): the reversal test below ignores spins under 1e-15 ω₀.
    let g = 2.0e9 / (2.0 * 1.3);
    s.simulation.dt = soilpen_core::scene::TimeStepSpec::Fixed(
        0.2 * soilpen_core::timestep::dt_rayleigh(r, 7800.0, g, 0.3),
    );
    sim(&s)
}

#[test]
fn constant_torque_cap_never_reverses_or_grows_the_spin() {
    // |ω| small enough that the cap I|ω|/dt, not μ_r R F_n, limits the torque.
    let w0 = 1e-3;
    let mut sim = spinning_sphere(w0);
    let mut prev = sim.energy();
    let e_rot0 = prev.rotational;
    let mut w_prev = w0;
    for step in 0..200 {
        sim.step(1).unwrap();
        let e = sim.energy();
        let w = sim.angular_velocities()[0][0];
        // Below 1e-15 ω₀ the spin is rounding (a few ulps of the sums that
        // made it), and its sign is not physics.
        let rounding = 1e-15 * w0;
        assert!(
            (w * w_prev >= 0.0 || w.abs().max(w_prev.abs()) < rounding)
                && w.abs() <= w_prev.abs() * (1.0 + 1e-12) + rounding,
            "step {step}: spin {w_prev:e} -> {w:e} (reversed or grew)"
        );
        assert!(
            e.rotational <= prev.rotational * (1.0 + 1e-12) + 1e-30,
            "step {step}: rotational energy grew {:e} -> {:e}",
            prev.rotational,
            e.rotational
        );
        prev = e;
        w_prev = w;
    }
    let e = sim.energy();
    println!(
        "final spin {w_prev:e} (from {w0:e}); rolling dissipated {:e} J of the initial spin energy {e_rot0:e} J",
        e.rolling
    );
    assert!(w_prev.abs() < 1e-6 * w0, "spin stopped: {w_prev:e}");
}

/// The rolling books close while `ω_r` chatters. With the cap active the
/// torque is `T_n = −I p_n/dt`, `p_n = ω_{n−1/2} + T_{n−1} dt/(2I)` the
/// predicted spin, so `u_n = T_n dt/(2I)` obeys `u_n = (u_{n−2} − u_{n−1})/2`
/// with `u_0 = −ω₀/2`, `u_1 = 0`: `u_n = −(ω₀/3) 2^−n − (ω₀/6)(−1)^n`. The
/// full-step spin `ω_n = ω_{n−1/2} + u_n` goes to 0, but the half-step spin
/// `ω_{n+1/2} = −u_{n−1}` keeps flipping between ±ω₀/6: the predicted spin
/// has the wrong sign every other step and the torque then *accelerates* the
/// spin. Booked as `M|ω_pred| dt`, the rolling dissipation came out 2.2 E₀
/// (the books created 1.2 E₀). Booked exactly (work `M_n·ω_n dt`, one step
/// late), the books equal the loss of half-step spin energy, so the
/// full-step residual `E₀ − E_rot − D_rolling` is the energy still in the
/// chatter, `½ I (ω₀/6)² = E₀/36`, to rounding (1e-9: 200 steps of sums of
/// terms of size E₀).
#[test]
fn rolling_books_close_while_the_spin_chatters() {
    let w0 = 1e-3;
    let mut sim = spinning_sphere(w0);
    let e_rot0 = sim.energy().rotational;
    sim.step(200).unwrap();
    let e = sim.energy();
    let residual = e_rot0 - e.rotational - e.rolling;
    println!(
        "E0 {e_rot0:e} J, rotational {:e} J, rolling {:e} J, residual {residual:e} J = {:.9} E0 (expected 1/36 = {:.9})",
        e.rotational,
        e.rolling,
        residual / e_rot0,
        1.0 / 36.0
    );
    assert!((residual / e_rot0 - 1.0 / 36.0).abs() < 1e-9);
    // The whole balance: the normal contact is at rest (its error is far below).
    assert!(
        (e.balance / e_rot0 - 1.0 / 36.0).abs() < 1e-6,
        "{}",
        e.balance
    );
}
