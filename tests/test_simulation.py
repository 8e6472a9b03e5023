"""soilpen.Simulation from Python, checked against Hertz theory and conservation laws."""
import json
import math
import os
import subprocess
import sys

import numpy as np
import pytest

import soilpen

GLASS = {"name": "glass", "youngs_modulus": 4.8e10, "poisson_ratio": 0.2, "density": 2800.0}


# The simulation, material and law of `two_spheres` as TOML (no particles).
GLASS_SCENE_TOML = """
[simulation]
duration = 2.0e-4
gravity = [0.0, 0.0, 0.0]

[[materials]]
name = "glass"
youngs_modulus = 4.8e10
poisson_ratio = 0.2
density = 2800.0

[[interactions]]
materials = ["glass", "glass"]
model = "hertz-mindlin"
restitution = 1.0
"""


def two_spheres(dt="auto", threads=0, restitution=1.0, gap=1e-4, speed=10.0, friction=0.0):
    """Chung & Ooi test 1: two equal glass spheres, head-on at ±speed."""
    r = 0.01
    return {
        "simulation": {"duration": 2e-4, "dt": dt, "gravity": [0.0, 0.0, 0.0], "threads": threads},
        "materials": [GLASS],
        "interactions": [
            {"materials": ["glass", "glass"], "model": "hertz-mindlin", "restitution": restitution,
             "friction": friction}
        ],
        "particles": [
            {"position": [-(r + gap), 0.0, 0.0], "velocity": [speed, 0.0, 0.0], "radius": r, "material": "glass"},
            {"position": [r + gap, 0.0, 0.0], "velocity": [-speed, 0.0, 0.0], "radius": r, "material": "glass"},
        ],
    }


def hertz_reference(r=0.01, v_rel=20.0, e=4.8e10, nu=0.2, rho=2800.0):
    """REFERENCES.md §3: analytic Hertz impact of two equal spheres."""
    m = rho * 4.0 / 3.0 * math.pi * r**3
    m_eff = m / 2.0
    r_eff = r / 2.0
    e_eff = 1.0 / (2.0 * (1.0 - nu**2) / e)
    delta = (15.0 * m_eff * v_rel**2 / (16.0 * e_eff * math.sqrt(r_eff))) ** 0.4
    force = 4.0 / 3.0 * e_eff * math.sqrt(r_eff) * delta**1.5
    t_c = 2.8683 * (m_eff**2 / (r_eff * e_eff**2 * v_rel)) ** 0.2
    return delta, force, t_c


def test_head_on_hertz_overlap_and_contact_time():
    delta_ref, _, t_c = hertz_reference()
    sim = soilpen.Simulation.from_dict(two_spheres(dt=t_c / 400.0))
    max_overlap = 0.0
    in_contact = 0
    while sim.time < 1.5e-4:
        sim.step(1)
        p = sim.positions
        overlap = 0.02 - np.linalg.norm(p[1] - p[0])
        if overlap > 0:
            in_contact += 1
        max_overlap = max(max_overlap, overlap)
    assert max_overlap == pytest.approx(delta_ref, rel=0.01)
    assert in_contact * sim.dt == pytest.approx(t_c, rel=0.01)
    # Elastic, frictionless: the spheres leave with their approach speed.
    v = sim.velocities
    assert v[0, 0] == pytest.approx(-10.0, rel=1e-3)
    assert v[1, 0] == pytest.approx(10.0, rel=1e-3)


def test_energy_books_close_for_elastic_collision():
    _, _, t_c = hertz_reference()
    sim = soilpen.Simulation.from_dict(two_spheres(dt=t_c / 200.0))
    e0 = sim.energy["kinetic"]
    sim.run()
    e = sim.energy
    assert set(e) >= {"kinetic", "rotational", "elastic", "damping", "friction", "crushing", "gravity_work", "balance"}
    assert e["crushing"] == 0.0  # no [[crushing]] rule: no grain crushes
    assert abs(e["balance"]) < 1e-6 * e0
    assert e["kinetic"] == pytest.approx(e0, rel=1e-4)


def test_damped_collision_dissipates_and_books_close():
    _, _, t_c = hertz_reference()
    sim = soilpen.Simulation.from_dict(two_spheres(dt=t_c / 200.0, restitution=0.5))
    e0 = sim.energy["kinetic"]
    sim.run()
    e = sim.energy
    assert e["damping"] > 0.5 * e0
    assert abs(e["balance"]) < 1e-3 * e0


def test_state_arrays_have_numpy_shapes():
    sim = soilpen.Simulation.from_dict(two_spheres())
    assert sim.positions.shape == (2, 3) and sim.positions.dtype == np.float64
    assert sim.velocities.shape == (2, 3)
    assert sim.angular_velocities.shape == (2, 3)
    assert sim.radii.shape == (2,)
    assert sim.step_count == 0 and sim.time == 0.0
    sim.step(10)
    assert sim.step_count == 10
    assert sim.time == pytest.approx(10 * sim.dt)
    assert isinstance(sim.dt_reason, str) and sim.dt_reason


def test_from_toml_matches_from_dict(tmp_path):
    scene = tmp_path / "scene.toml"
    scene.write_text(
        GLASS_SCENE_TOML
        + """
[[particles]]
position = [-0.0101, 0.0, 0.0]
velocity = [10.0, 0.0, 0.0]
radius = 0.01
material = "glass"

[[particles]]
position = [0.0101, 0.0, 0.0]
velocity = [-10.0, 0.0, 0.0]
radius = 0.01
material = "glass"
"""
    )
    a = soilpen.Simulation.from_toml(str(scene))
    b = soilpen.Simulation.from_dict(two_spheres())
    a.step(300)
    b.step(300)
    assert a.dt == b.dt
    np.testing.assert_array_equal(a.positions, b.positions)


def test_thread_count_gives_identical_bits():
    rng = np.random.default_rng(1)
    particles = []
    for i in range(4):
        for j in range(4):
            for k in range(4):
                jitter = rng.uniform(-1e-4, 1e-4, 3)
                particles.append({
                    "position": (np.array([i, j, k]) * 0.0021 + jitter).tolist(),
                    "velocity": rng.uniform(-0.5, 0.5, 3).tolist(),
                    "radius": 0.001,
                    "material": "glass",
                })
    runs = []
    for threads in (1, 2):
        scene = {
            "simulation": {"duration": 1e-3, "threads": threads},
            "materials": [GLASS],
            "interactions": [{"materials": ["glass", "glass"], "model": "hertz-mindlin",
                              "restitution": 0.5, "friction": 0.4}],
            "particles": particles,
            "walls": [{"type": "box", "min": [-0.002, -0.002, -0.002], "max": [0.01, 0.01, 0.01],
                       "open_top": True, "material": "glass"}],
        }
        sim = soilpen.Simulation.from_dict(scene)
        sim.step(500)
        runs.append((sim.threads, sim.positions, sim.velocities, sim.angular_velocities))
    assert runs[0][0] == 1 and runs[1][0] == 2
    for a, b in zip(runs[0][1:], runs[1][1:]):
        assert np.array_equal(a, b)


def test_scene_error_carries_line_and_key(tmp_path):
    scene = tmp_path / "bad.toml"
    scene.write_text('[simulation]\nduration = 1.0\ndt = "fast"\n')
    with pytest.raises(soilpen.SceneError) as info:
        soilpen.Simulation.from_toml(str(scene))
    err = info.value
    assert isinstance(err, ValueError)
    assert err.line == 3 and err.key == "simulation.dt"
    assert err.file.endswith("bad.toml")
    assert "auto" in str(err)


def test_unreachable_bed_density_names_the_scene_file(tmp_path):
    # Found while the bed is generated (after loading), yet placed in the file.
    text = "\n".join([
        "[simulation]", "duration = 1.0e-5", "gravity = [0.0, 0.0, -9.81]", "",
        "[[materials]]", 'name = "glass"', "youngs_modulus = 4.8e10", "poisson_ratio = 0.2",
        "density = 2800.0", "",
        "[[interactions]]", 'materials = ["glass", "glass"]', 'model = "hertz-mindlin"',
        "restitution = 0.5", "friction = 0.3", "",
        "[bed]", "min = [0.0, 0.0, 0.0]", "max = [0.012, 0.012, 0.01]", 'material = "glass"',
        "target_density = 2600.0", "",
        "[bed.radii]", 'distribution = "uniform"', "radius_min = 1.0e-3", "radius_max = 1.3e-3", "",
    ])
    scene = tmp_path / "dense.toml"
    scene.write_text(text)
    with pytest.raises(soilpen.SceneError) as info:
        soilpen.Simulation.from_toml(str(scene))
    err = info.value
    line = text.splitlines().index("target_density = 2600.0") + 1
    assert err.file.endswith("dense.toml") and err.line == line, str(err)
    assert err.key == "bed.target_density"
    assert "<scene>" not in str(err) and "expected a target below" in str(err)


def test_dict_scene_error_names_key():
    bad = two_spheres()
    bad["particles"][1]["radius"] = -1.0
    with pytest.raises(soilpen.SceneError, match="radius") as info:
        soilpen.Simulation.from_dict(bad)
    assert info.value.key == "particles[1].radius"
    bad = two_spheres()
    bad["simulation"]["colour"] = "red"
    with pytest.raises(soilpen.SceneError, match="colour"):
        soilpen.Simulation.from_dict(bad)


def test_missing_file_is_a_clear_error(tmp_path):
    with pytest.raises((soilpen.SceneError, OSError), match="nonexistent"):
        soilpen.Simulation.from_toml(str(tmp_path / "nonexistent.toml"))


def test_user_dt_above_stable_limit_is_refused():
    with pytest.raises(soilpen.SceneError, match="limit"):
        soilpen.Simulation.from_dict(two_spheres(dt=1e-3))


def test_overlapping_start_aborts_with_stability_error():
    scene = two_spheres(gap=-0.005, speed=0.0)  # overlap 1 cm: half the radius
    with pytest.raises(soilpen.StabilityError) as info:
        sim = soilpen.Simulation.from_dict(scene)
        sim.step(10)
    assert info.value.quantity
    assert info.value.step >= 0


def test_scene_error_column_is_that_of_the_bad_value(tmp_path):
    # `dt = "fast"`: the value starts at column 6 of line 2 (1-based).
    scene = tmp_path / "bad.toml"
    scene.write_text('[simulation]\ndt = "fast"\nduration = 1.0\n')
    with pytest.raises(soilpen.SceneError) as info:
        soilpen.Simulation.from_toml(str(scene))
    assert (info.value.line, info.value.column) == (2, 6), str(info.value)


def test_contact_count_counts_touching_pairs_not_listed_ones():
    # Gap 0.1 mm, inside the neighbour skin (0.2 r = 2 mm): listed, not touching.
    sim = soilpen.Simulation.from_dict(two_spheres(gap=1e-4, speed=1.0))
    assert sim.contact_count == 0
    counts = []
    for _ in range(4000):
        sim.step(1)
        counts.append(sim.contact_count)
        gap = sim.positions[1, 0] - sim.positions[0, 0] - 2 * 0.01
        assert sim.contact_count == (1 if gap < 0.0 else 0), (sim.step_count, gap)
        if counts[-1] == 0 and 1 in counts:
            break
    assert 1 in counts and counts[-1] == 0  # the contact began and ended


def bed_csv(path):
    path.write_text("x,y,z,radius\n0.0,0.0,0.0,0.01\n0.05,0.0,0.0,0.01\n")


def scene_with_particle_file(csv_path):
    scene = two_spheres()
    del scene["particles"]
    scene["particle_files"] = [{"path": csv_path, "material": "glass"}]
    return scene


def test_particle_file_is_found_beside_the_scene_file(tmp_path, monkeypatch):
    (tmp_path / "case").mkdir()
    bed_csv(tmp_path / "case" / "bed.csv")
    scene = tmp_path / "case" / "scene.toml"
    scene.write_text(GLASS_SCENE_TOML + '\n[[particle_files]]\npath = "bed.csv"\nmaterial = "glass"\n')
    monkeypatch.chdir(tmp_path)  # not the scene's directory
    sim = soilpen.Simulation.from_toml(str(scene))
    assert np.array_equal(sim.positions, [[0.0, 0.0, 0.0], [0.05, 0.0, 0.0]])
    assert np.array_equal(sim.radii, [0.01, 0.01])


def test_particle_file_of_a_dict_scene_is_relative_to_the_working_directory(tmp_path, monkeypatch):
    (tmp_path / "case").mkdir()
    bed_csv(tmp_path / "case" / "bed.csv")
    monkeypatch.chdir(tmp_path / "case")
    sim = soilpen.Simulation.from_dict(scene_with_particle_file("bed.csv"))
    assert len(sim) == 2 and sim.positions[1, 0] == 0.05
    monkeypatch.chdir(tmp_path)
    with pytest.raises(soilpen.SceneError, match="bed.csv"):
        soilpen.Simulation.from_dict(scene_with_particle_file("bed.csv"))


@pytest.mark.parametrize("env_threads", ["1", "2", "3"])
def test_threads_zero_takes_rayon_num_threads(env_threads):
    # In a child process, as the variable is read when the pool is made.
    code = (
        "import json, sys, soilpen; "
        "print(soilpen.Simulation.from_dict(json.loads(sys.argv[1])).threads)"
    )
    env = dict(os.environ, RAYON_NUM_THREADS=env_threads)
    out = subprocess.run(
        [sys.executable, "-c", code, json.dumps(two_spheres(threads=0))],
        env=env, capture_output=True, text=True, check=True,
    )
    assert out.stdout.strip() == env_threads
