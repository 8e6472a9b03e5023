//! Scene errors in `[bed]`, `[output]`, `[reference]` and `[surface]`:
//! each names the key and points at its line and column.

mod common;
use common::*;
use soilpen_core::scene::{Scene, SceneError};
use std::path::Path;

/// A sand `[bed]` with every optional section filled in.
fn good() -> String {
    r#"[simulation]
duration = 1.0e-3

"#
    .to_string()
        + &material("sand", 5.0e7, 0.3, 2650.0)
        + &hertz_mindlin("sand", "sand", 0.5, 0.5)
        + r#"[bed]
min = [0.0, 0.0, 0.0]
max = [0.012, 0.012, 0.01]
material = "sand"
target_density = 1350.0

[bed.radii]
distribution = "uniform"
radius_min = 1.0e-3
radius_max = 1.3e-3

[output]
dir = "results/test"
history_interval = 1.0e-5
snapshot_interval = 1.0e-4
checkpoint_interval = 0.0

[reference]
horizontal_m = 0.1
vertical_m = 0.0
skidding = false
source = "a test"

[surface]
point = [0.0, 0.0, 0.01]
normal = [0.0, 0.0, 1.0]
"#
}

fn err(text: &str) -> SceneError {
    Scene::from_toml_str(text, Some(Path::new("scene.toml"))).expect_err("scene should be refused")
}

/// The 1-based line of the first occurrence of `needle` in `text`.
fn line_of(text: &str, needle: &str) -> usize {
    let off = text.find(needle).expect("needle in text");
    text[..off].matches('\n').count() + 1
}

#[test]
fn the_good_scene_loads_with_every_section() {
    let s = Scene::from_toml_str(&good(), None).unwrap();
    assert_eq!(s.bed.as_ref().unwrap().target_density, 1350.0);
    assert_eq!(s.output.history_interval, Some(1e-5));
    assert_eq!(s.output.snapshots(), Some(1e-4));
    assert_eq!(s.reference.as_ref().unwrap().skidding, Some(false));
    assert_eq!(s.surface.as_ref().unwrap().normal, [0.0, 0.0, 1.0]);
    // Absent sections: defaults.
    let good = good();
    let bare = good.split("[bed]").next().unwrap();
    let s = Scene::from_toml_str(bare, None).unwrap();
    assert!(s.bed.is_none() && s.reference.is_none() && s.surface.is_none());
    assert_eq!(s.output.history_interval_or_default(1e-3), 1e-6);
    assert_eq!(s.output.snapshots(), None);
}

#[test]
fn bad_values_name_key_line_and_column() {
    let cases = [
        (
            "target_density = 1350.0",
            "target_density = -1.0",
            "bed.target_density",
            "> 0",
        ),
        (
            "material = \"sand\"\ntarget",
            "material = \"clay\"\ntarget",
            "bed.material",
            "unknown material",
        ),
        (
            "radius_max = 1.3e-3",
            "radius_max = 0.5e-3",
            "bed.radii.radius_max",
            "radius_min",
        ),
        (
            "history_interval = 1.0e-5",
            "history_interval = -1.0e-5",
            "output.history_interval",
            "≥ 0",
        ),
        (
            "snapshot_interval = 1.0e-4",
            "snapshot_interval = nan",
            "output.snapshot_interval",
            "finite",
        ),
        (
            "checkpoint_interval = 0.0",
            "checkpoint_interval = -5.0e-4",
            "output.checkpoint_interval",
            "≥ 0",
        ),
        (
            "horizontal_m = 0.1",
            "horizontal_m = -0.1",
            "reference.horizontal_m",
            "≥ 0",
        ),
        (
            "normal = [0.0, 0.0, 1.0]",
            "normal = [0.0, 0.0, 0.0]",
            "surface.normal",
            "not a direction",
        ),
        (
            "dir = \"results/test\"",
            "dir = \"\"",
            "output.dir",
            "empty",
        ),
    ];
    for (from, to, key, hint) in cases {
        let text = good().replacen(from, to, 1);
        let e = err(&text);
        let msg = e.to_string();
        assert_eq!(e.key(), key, "{msg}");
        assert!(msg.contains(hint), "{to}: {msg}");
        let loc = e.location().expect("a location");
        let first = to.lines().next().unwrap();
        assert_eq!(loc.line, Some(line_of(&text, first)), "{msg}");
        assert!(loc.column.is_some(), "{msg}");
        assert!(msg.starts_with("scene.toml:"), "{msg}");
    }
}

#[test]
fn unknown_keys_in_the_new_sections_are_refused_with_their_line() {
    for (after, bad) in [
        ("[output]\n", "snapshot_every = 1.0\n"),
        ("[reference]\n", "depth = 1.0\n"),
        ("[surface]\n", "height = 1.0\n"),
    ] {
        let text = good().replacen(after, &format!("{after}{bad}"), 1);
        let msg = err(&text).to_string();
        assert!(msg.contains("unknown field"), "{msg}");
        assert!(
            msg.contains(&format!("scene.toml:{}:", line_of(&text, bad))),
            "{msg}"
        );
    }
}

#[test]
fn a_bed_material_without_a_law_for_its_walls_is_refused() {
    let text = good().replacen(
        "material = \"sand\"\ntarget",
        "material = \"sand\"\nwall_material = \"steel\"\ntarget",
        1,
    ) + "\n"
        + &material("steel", 2.0e11, 0.3, 7800.0);
    let e = err(&text);
    assert_eq!(e.key(), "bed.wall_material", "{e}");
    assert!(e.to_string().contains("[\"sand\", \"steel\"]"), "{e}");
}
