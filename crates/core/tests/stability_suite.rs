//! The stability suite's small members (`cases/stability/`, 28 bodies each,
//! seconds in release): with `dt = "auto"` a member is stable (energy
//! balance error < 1 % of the input, overlap under the warning level, none
//! lost, no NaN) or says in the summary's warnings that Hertz left small
//! strain; a user dt at 2× the limit is refused before the run.
//! Restitution 0.1 is among the stable members since the auto step carries
//! the damped-stability factor (timestep/damping.rs): 5.2 % energy error
//! without it at dt_safety 0.2.

use soilpen_core::study::stability::{run_case, suite, StabilityCase, StabilityRow};
use std::path::{Path, PathBuf};

fn dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../cases/stability")
}

fn member(name: &str) -> StabilityCase {
    suite(&dir())
        .unwrap()
        .into_iter()
        .find(|c| c.name == name)
        .unwrap_or_else(|| panic!("member {name}"))
}

fn run(name: &str) -> StabilityRow {
    let r = run_case(&member(name)).unwrap();
    println!("{name}: {r:?}");
    r
}

#[test]
fn auto_dt_members_are_stable_across_stiffness_size_packing_restitution() {
    for name in [
        "stiffness_1e9",
        "stiffness_1e11",
        "speed_10",
        "size_ratio_5",
        "size_ratio_50",
        "packing_loose",
        "packing_dense",
        "restitution_1",
        "restitution_0.1",
    ] {
        let r = run(name);
        assert_eq!(r.verdict, "stable", "{name}: {r:?}");
        // The verdict's own criteria, restated against the numbers.
        assert!(r.energy_error.unwrap() < 0.01, "{name}: {r:?}");
        assert!(r.max_overlap.unwrap() < 0.05, "{name}: {r:?}");
        // The auto step resolves the contact at the fastest speed seen:
        // at least 10 steps per Hertz contact time at twice that speed.
        assert!(r.steps_per_contact.unwrap() > 10.0, "{name}: {r:?}");
        assert!(r.warnings.is_empty(), "{name}: {:?}", r.warnings);
    }
}

#[test]
fn soft_and_fast_impacts_say_they_left_small_strain() {
    // Hertz for a grain struck head on: (δ/R*)^{5/2} ≈ 5π ρ v² / E*, so
    // 1e7 Pa at 0.5 m/s and quartz at 100 and 1000 m/s overlap beyond the
    // 5 % warning level: the summary must say so rather than look fine.
    for name in ["stiffness_1e7", "speed_100", "speed_1000"] {
        let r = run(name);
        assert!(
            r.verdict.starts_with("outside small strain"),
            "{name}: {r:?}"
        );
        assert!(
            r.warnings.iter().any(|w| w.contains("beyond small strain")),
            "{name}: {:?}",
            r.warnings
        );
        assert!(r.max_overlap.unwrap() > 0.05, "{name}: {r:?}");
    }
}

#[test]
fn a_user_dt_above_the_limit_is_refused_before_the_run() {
    let r = run("user_dt (2× limit)");
    assert_eq!(r.verdict, "refused before the run");
    assert!(r.dt.is_none() && r.energy_error.is_none());
    assert!(
        r.dt_reason.contains("above the stable limit"),
        "{}",
        r.dt_reason
    );
}

#[test]
fn a_user_dt_at_or_below_the_stable_limit_is_stable() {
    // The limit is the measured stable fraction of the Rayleigh/contact
    // times (timestep.rs), so the packed member is stable at 1× and 0.5×.
    for name in ["user_dt (0.5× limit)", "user_dt (1× limit)"] {
        let r = run(name);
        assert_eq!(r.verdict, "stable", "{name}: {r:?}");
    }
}
