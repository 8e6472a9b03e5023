//! TOML fragments that many test scenes repeat: `[simulation]`, material,
//! interaction and wall blocks. Each returns its block followed by a blank
//! line, so blocks concatenate into a scene; numbers are written with `{:?}`
//! (shortest text that reads back as the same `f64`, always a TOML float).

/// The `[simulation]` block: `duration`, an optional fixed `dt`, an optional
/// `gravity` vector and the thread count.
pub fn simulation(
    duration: f64,
    dt: Option<f64>,
    gravity: Option<[f64; 3]>,
    threads: usize,
) -> String {
    let mut s = format!("[simulation]\nduration = {duration:?}\n");
    if let Some(dt) = dt {
        s.push_str(&format!("dt = {dt:?}\n"));
    }
    if let Some(g) = gravity {
        s.push_str(&format!("gravity = {g:?}\n"));
    }
    s + &format!("threads = {threads}\n\n")
}

/// An elastic `[[materials]]` block.
pub fn material(name: &str, youngs_modulus: f64, poisson_ratio: f64, density: f64) -> String {
    format!(
        "[[materials]]\nname = \"{name}\"\nyoungs_modulus = {youngs_modulus:?}\n\
         poisson_ratio = {poisson_ratio:?}\ndensity = {density:?}\n\n"
    )
}

/// A `hertz-mindlin` `[[interactions]]` block between `a` and `b` with a
/// sliding friction coefficient.
pub fn hertz_mindlin(a: &str, b: &str, restitution: f64, friction: f64) -> String {
    let block = hertz_mindlin_default_friction(a, b, restitution);
    let head = block.trim_end_matches('\n');
    format!("{head}\nfriction = {friction:?}\n\n")
}

/// A `hertz-mindlin` `[[interactions]]` block that leaves friction at its
/// default.
pub fn hertz_mindlin_default_friction(a: &str, b: &str, restitution: f64) -> String {
    format!(
        "[[interactions]]\nmaterials = [\"{a}\", \"{b}\"]\nmodel = \"hertz-mindlin\"\n\
         restitution = {restitution:?}\n\n"
    )
}

/// `interaction` (a block from [`hertz_mindlin`]) with a rolling friction
/// coefficient and, if given, a rolling model added.
pub fn with_rolling(interaction: &str, rolling_friction: f64, model: Option<&str>) -> String {
    let mut s = interaction.trim_end_matches('\n').to_string();
    s.push_str(&format!("\nrolling_friction = {rolling_friction:?}\n"));
    if let Some(m) = model {
        s.push_str(&format!("rolling_model = \"{m}\"\n"));
    }
    s + "\n"
}

/// An open-topped box wall from the origin to `max`.
pub fn open_box(max: [f64; 3], material: &str) -> String {
    format!(
        "[[walls]]\ntype = \"box\"\nmin = [0.0, 0.0, 0.0]\nmax = {max:?}\nopen_top = true\n\
         material = \"{material}\"\n\n"
    )
}

/// A plane wall through `point` with outward `normal`.
pub fn plane_wall(point: [f64; 3], normal: [f64; 3], material: &str) -> String {
    format!(
        "[[walls]]\ntype = \"plane\"\npoint = {point:?}\nnormal = {normal:?}\n\
         material = \"{material}\"\n\n"
    )
}

/// A rigid sphere of `material` as the `[projectile]` block.
pub fn rigid_sphere(
    material: &str,
    diameter: f64,
    position: [f64; 3],
    velocity: [f64; 3],
) -> String {
    format!(
        "[projectile]\nkind = \"rigid\"\nmaterial = \"{material}\"\nshape = \"sphere\"\n\
         diameter = {diameter:?}\nposition = {position:?}\nvelocity = {velocity:?}\n\n"
    )
}

/// The `[surface]` block: the plane depths are measured from.
pub fn surface(point: [f64; 3], normal: [f64; 3]) -> String {
    format!("[surface]\npoint = {point:?}\nnormal = {normal:?}\n\n")
}

/// The laws and container of the jostling-bed determinism and checkpoint
/// scenes: sand (E 100 MPa) and steel (E 200 GPa, 7800 kg/m³); sand–sand
/// restitution 0.5, friction 0.5 and spring–dashpot rolling 0.1; sand–steel
/// restitution 0.4, friction 0.3 and, if given, spring–dashpot rolling; an
/// open steel box of 30 × 30 × 100 mm.
pub fn rolling_sand_in_steel_box(sand_steel_rolling: Option<f64>) -> String {
    let sand_steel = hertz_mindlin("sand", "steel", 0.4, 0.3);
    let sand_steel = match sand_steel_rolling {
        Some(mu) => with_rolling(&sand_steel, mu, Some("spring-dashpot")),
        None => sand_steel,
    };
    material("sand", 1.0e8, 0.3, 2650.0)
        + &material("steel", 2.0e11, 0.3, 7800.0)
        + &with_rolling(
            &hertz_mindlin("sand", "sand", 0.5, 0.5),
            0.1,
            Some("spring-dashpot"),
        )
        + &sand_steel
        + &open_box([0.03, 0.03, 0.1], "steel")
}

/// A `linear` spring–dashpot `[[interactions]]` block between `a` and `b`.
pub fn linear(
    a: &str,
    b: &str,
    restitution: f64,
    normal_stiffness: f64,
    tangential_stiffness: f64,
) -> String {
    format!(
        "[[interactions]]\nmaterials = [\"{a}\", \"{b}\"]\nmodel = \"linear\"\n\
         restitution = {restitution:?}\nnormal_stiffness = {normal_stiffness:?}\n\
         tangential_stiffness = {tangential_stiffness:?}\n\n"
    )
}

/// Soft steel (E 2 GPa, 7800 kg/m³) over a steel plane through the origin
/// facing +z, `dt_safety` 0.2 on one thread: the rolling tests' scene. The
/// steel–steel law has restitution 0.3 and then the `law_extra` lines.
pub fn soft_steel_on_plane(law_extra: &str) -> String {
    let law = hertz_mindlin_default_friction("steel", "steel", 0.3);
    "[simulation]\nduration = 1.0\ndt_safety = 0.2\nthreads = 1\n\n".to_string()
        + &material("steel", 2.0e9, 0.3, 7800.0)
        + law.trim_end_matches('\n')
        + "\n"
        + law_extra
        + "\n\n"
        + &plane_wall([0.0; 3], [0.0, 0.0, 1.0], "steel")
}

/// A `[[particles]]` block: one sphere of `material`.
pub fn particle(position: [f64; 3], velocity: [f64; 3], radius: f64, material: &str) -> String {
    format!(
        "[[particles]]\nposition = {position:?}\nvelocity = {velocity:?}\nradius = {radius:?}\n\
         material = \"{material}\"\n\n"
    )
}
