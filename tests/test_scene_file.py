"""Scene files: the shipped lab scene against the same scene built call by call in Python, a
scene of every feature round-tripped (load, run, save) against its Python twin, wrong fields
named by their path and line, and ``python -m pourkit run``."""

from __future__ import annotations

import doctest
import re
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import trimesh

import pourkit
from pourkit import scene, scene_file
from pourkit.__main__ import main


def readouts(world: pourkit.World) -> list[Any]:
    """Every read-out a run is judged by: ledger, each container's figures and pose, the
    falling liquid."""
    ledger = world.ledger()
    out: list[Any] = [world.time, ledger.initial, ledger.emitted, ledger.held, ledger.falling, ledger.spilled]
    out += [[ledger.held_by[c] for c in world.containers()], world.key_particle_positions().tobytes()]
    out += [world.droplet_positions().tobytes(), world.dense_particle_positions().tobytes()]
    for c in world.containers():
        position, rotation = world.pose(c)
        out += [world.container_name(c), world.volume(c), world.level(c), position.tobytes(), rotation.tobytes()]
        out += [world.color(c).tobytes(), world.species_amounts(c)]
    return out


def lab_by_hand(model: str, particles_per_ml: float) -> pourkit.World:
    """The lab scene as scene.py built it before it became a file: every call spelled out."""
    world = pourkit.World(model=model, particles_per_ml=particles_per_ml)  # type: ignore[arg-type]
    world.add_tap((0.0, 0.35, 0.0), speed=0.3, flow_rate=30 * pourkit.ML)
    shared = pourkit.OneEuroFilter()
    cup = world.add_container(pourkit.Cup(radius=0.035, height=0.09), position=(0.0, 0.15, 0.0), name="cup", filter=shared)
    beaker = world.add_container(
        pourkit.Beaker(radius=0.045, height=0.1, spout_depth=0.008),
        position=(0.36, 0.0, 0.0),
        name="beaker",
        color=(0.9, 0.5, 0.3, 0.5),
        filter=shared,
    )
    world.feed_track(cup, scene.shipped_track("lab_cup"))
    world.feed_track(beaker, scene.shipped_track("lab_beaker"))
    return world


# Key particles through the catch, the carry and the pour (8 s); the dense cloud, thinned to
# 20 particles per mL, through the catch (2 s).
@pytest.mark.parametrize(("model", "steps"), [("key_particles", 480), ("dense_particles", 120)])
def test_the_shipped_lab_file_is_the_lab_scene_built_by_hand(model: str, steps: int) -> None:
    from_file = scene.lab_scene(model, particles_per_ml=20.0).world
    by_hand = lab_by_hand(model, particles_per_ml=20.0)
    assert readouts(from_file) == readouts(by_hand)
    for _ in range(steps):
        from_file.step(1 / 60)
        by_hand.step(1 / 60)
    assert readouts(from_file) == readouts(by_hand)
    assert from_file.volume(from_file.containers()[steps // 480]) > 50 * pourkit.ML  # it caught, it poured


SCENE = """\
# every feature a scene file has
species = ["acid", "base"]

[world]
model = "key_particles"
join_distance = 0.015
seed = 7
splash_max_droplets = 3

[[taps]]
name = "water"
position = [0.0, 0.35, 0.0]
flow_rate = 25e-6
species = { base = 100.0 }

[[taps]]
name = "side"
position = [0.3, 0.3, 0.0]
direction = [-1.0, 0.0, 0.0]
speed = 0.4
flow_rate = 10e-6
color = [0.9, 0.2, 0.2, 0.6]
open = false

[[containers]]
name = "flask"
shape = "cone"
bottom_radius = 0.05
top_radius = 0.02
height = 0.12
position = [0.0, 0.0, 0.0]
volume = 40e-6
species = { acid = 50.0 }
holes = [{ center = [0.0, 0.02, 0.0499], normal = [0.0, 0.0, 1.0], radius = 0.001 }]

[[containers]]                  # the tub
name = "tub"
shape = "box"
size = [0.2, 0.05, 0.2]
position = [0.3, 0.0, 0.3]

[[containers]]
name = "jar"
shape = "mesh"
file = "jar.stl"
position = [-0.3, 0.0, 0.0]
rotation = [0.0, 0.0, 0.0, 1.0]
filter = { min_cutoff = 2.0, beta = 0.1 }
max_extrapolation = 0.1
track = "jar.csv"

[output]
seconds = 1.5
hz = 50
size = [160, 90]
glb = "end.glb"
camera = { position = [0.0, 0.4, 0.9], target = [0.0, 0.1, 0.0], fov_y_degrees = 40.0 }
"""


def jar() -> trimesh.Trimesh:
    """A closed cylinder, 3 cm radius and 8 cm high, standing on y = 0."""
    along_z = trimesh.creation.cylinder(radius=0.03, height=0.08, sections=32)
    x, y, z = np.asarray(along_z.vertices).T
    upright = np.stack([x, z + 0.04, -y], axis=1)  # a quarter turn about x: z becomes y
    return trimesh.Trimesh(vertices=upright, faces=np.asarray(along_z.faces))


def jar_track() -> np.ndarray:
    t = np.linspace(0.0, 1.5, 46)
    track = np.zeros((t.size, 8))
    track[:, 0] = t
    track[:, 1] = -0.3 + 0.1 * t
    track[:, 7] = 1.0
    return track


def write_scene(folder: Path, text: str = SCENE) -> Path:
    jar().export(folder / "jar.stl")
    pourkit.save_track_csv(folder / "jar.csv", jar_track())
    path = folder / "scene.toml"
    path.write_text(text)
    return path


def built_in_python(folder: Path) -> pourkit.World:
    """The same scene as :data:`SCENE`, call by call."""
    world = pourkit.World(model="key_particles", join_distance=0.015, seed=7, splash_max_droplets=3)
    world.add_species("acid")
    world.add_species("base")
    world.add_tap((0.0, 0.35, 0.0), flow_rate=25e-6, species={"base": 100.0})
    world.add_tap((0.3, 0.3, 0.0), direction=(-1, 0, 0), speed=0.4, flow_rate=10e-6, color=(0.9, 0.2, 0.2, 0.6), open=False)
    world.add_container(
        pourkit.Cone(0.05, 0.02, 0.12),
        position=(0.0, 0.0, 0.0),
        volume=40e-6,
        species={"acid": 50.0},
        holes=[((0.0, 0.02, 0.0499), (0.0, 0.0, 1.0), 0.001)],
        name="flask",
    )
    world.add_container(pourkit.Box(0.2, 0.05, 0.2), position=(0.3, 0.0, 0.3), name="tub")
    cavity = pourkit.Cavity.from_trimesh(trimesh.load(folder / "jar.stl", force="mesh"))
    jar_id = world.add_container(
        cavity,
        position=(-0.3, 0.0, 0.0),
        rotation=(0, 0, 0, 1),
        filter=pourkit.OneEuroFilter(min_cutoff=2.0, beta=0.1),
        max_extrapolation=0.1,
        name="jar",
    )
    world.feed_track(jar_id, pourkit.load_track_csv(folder / "jar.csv"))
    return world


def test_a_scene_file_round_trip_gives_what_the_same_scene_built_in_python_gives(tmp_path: Path) -> None:
    loaded = pourkit.load_scene(write_scene(tmp_path))
    assert list(loaded.taps) == ["water", "side"] and list(loaded.containers) == ["flask", "tub", "jar"]
    written = loaded.run(progress=False)  # 1.5 s at 50 Hz, then [output].glb
    assert written == [tmp_path / "end.glb"]
    twin = built_in_python(tmp_path)
    for _ in range(75):
        twin.step(1 / 50)
    assert readouts(loaded.world) == readouts(twin)
    pourkit.export_gltf(twin, tmp_path / "twin.glb")
    assert (tmp_path / "end.glb").read_bytes() == (tmp_path / "twin.glb").read_bytes()
    flask = loaded.containers["flask"]
    assert loaded.world.species_amounts(flask)["base"] > 0  # the tap's base reached the flask
    assert loaded.world.pose(loaded.containers["jar"])[0][0] == pytest.approx(-0.15, abs=0.01)  # the track moved it


def test_world_keywords_given_to_load_scene_win_over_the_file(tmp_path: Path) -> None:
    loaded = pourkit.load_scene(write_scene(tmp_path), model="dense_particles", seed=3)
    assert loaded.world.model == "dense_particles"
    assert scene_file.parse_scene(tmp_path / "scene.toml").world["seed"] == 7


def line_of(text: str, needle: str) -> int:
    """The last line of ``text`` holding ``needle``."""
    return max(i for i, line in enumerate(text.splitlines(), start=1) if needle in line)


# (what is replaced in SCENE, by what, the key path the error names, the text of its line, what it says)
WRONG = [
    ("splash_max_droplets = 3", "splash_max_droplet = 3", "world.splash_max_droplet", "splash_max_droplet", "unknown key"),
    ("splash_max_droplets = 3", "splash_max_droplets = 300", "world.splash_max_droplets", "splash_max_droplets", "ValueError"),
    ("join_distance = 0.015", 'join_distance = "1.5cm"', "world.join_distance", "join_distance", "TypeError"),
    ('species = ["acid", "base"]', 'species = ["acid", 2]', "species[1]", "species = [", "a name"),
    ("flow_rate = 10e-6", "flow_rate = -10e-6", "taps[1].flow_rate", "flow_rate = -10e-6", "flow_rate"),
    ("direction = [-1.0, 0.0, 0.0]", "direction = [-1.0, 0.0]", "taps[1].direction", "direction", "3 numbers"),
    ("speed = 0.4", "speed = 0.4\nspeeed = 1", "taps[1].speeed", "speeed", "unknown key"),
    ("species = { base = 100.0 }", "species = { bse = 100.0 }", "taps[0].species", "bse", "KeyError"),
    ("top_radius = 0.02", "top_radius = -0.02", "containers[0].top_radius", "top_radius = -0.02", "top_radius"),
    ("top_radius = 0.02", 'top_radius = "2cm"', "containers[0].top_radius", "top_radius", "TypeError"),
    ('shape = "box"', 'shape = "bowl"', "containers[1].shape", 'shape = "bowl"', "must be one of"),
    ('shape = "box"', 'kind = "box"', "containers[1].shape", "# the tub", "missing"),
    ("size = [0.2, 0.05, 0.2]", "radius = 0.2", "containers[1].radius", "radius = 0.2", "unknown key"),
    ('file = "jar.stl"', 'file = "nope.stl"', "containers[2].file", "nope.stl", "no such file"),
    ('track = "jar.csv"', 'track = "jar.stl"', "containers[2].track", "track =", "jar.stl"),
    ("min_cutoff = 2.0", "min_cutof = 2.0", "containers[2].filter.min_cutof", "filter =", "unknown key"),
    ("max_extrapolation = 0.1", "max_extrapolation = -1.0", "containers[2].max_extrapolation", "max_extrapolation", "max_extrapolation"),
    ("radius = 0.001 }", "radius = 0.001, depth = 1 }", "containers[0].holes[0].depth", "holes =", "unknown key"),
    ('name = "tub"', 'name = "flask"', "containers[1].name", 'name = "flask"', "a second container"),
    ("size = [160, 90]", "size = [160.5, 90]", "output.size", "size = [160.5", "positive whole numbers"),
    ("fov_y_degrees = 40.0", "fov_y_degree = 40.0", "output.camera.fov_y_degree", "camera =", "unknown key"),
    ("hz = 50", "hz = 0", "output.hz", "hz = 0", "greater than 0"),
]


@pytest.mark.parametrize(("old", "new", "key", "on_line", "says"), WRONG, ids=[w[2] for w in WRONG])
def test_a_wrong_field_names_its_path_and_line(tmp_path: Path, old: str, new: str, key: str, on_line: str, says: str) -> None:
    assert old in SCENE
    text = SCENE.replace(old, new, 1)
    path = write_scene(tmp_path, text)
    with pytest.raises(scene_file.SceneError) as raised:
        pourkit.load_scene(path)
    error = raised.value
    line = line_of(text, on_line)
    assert (error.key, error.line, error.file) == (key, line, path), str(error)
    assert str(error).startswith(f"{path}:{line}: {key}: ") and says in str(error), str(error)


def test_a_file_that_is_not_toml_says_where(tmp_path: Path) -> None:
    path = write_scene(tmp_path, SCENE.replace("seed = 7", "seed = = 7"))
    with pytest.raises(scene_file.SceneError, match=rf"{path}:{line_of(SCENE, 'seed = 7')}: not TOML"):
        pourkit.load_scene(path)
    with pytest.raises(scene_file.SceneError, match="cannot be read"):
        pourkit.load_scene(tmp_path / "missing.toml")


def test_the_module_docs_example_runs() -> None:
    failed, attempted = doctest.testmod(scene_file)
    assert attempted > 0 and failed == 0


def test_key_lines_follows_tables_arrays_of_tables_and_dotted_keys() -> None:
    text = '[world]\nseed = 1\n[[a]]\nx.y = 2\n[[a]]\n"x" = 3\ns = """\nz = 4\n"""\n[[a.b]]\nq = 5\n[c.d]\nr = 6\n'
    text += "[[a.a]]\nt = 7\n"
    lines = scene_file.key_lines(text)
    assert lines[("a", 1, "a", 0, "t")] == 15
    assert lines[("world", "seed")] == 2 and lines[("a", 0, "x", "y")] == 4 and lines[("a", 1, "x")] == 6
    assert ("a", 1, "z") not in lines  # inside a multi-line string
    assert lines[("a", 1, "b", 0, "q")] == 11 and lines[("c", "d", "r")] == 13


def test_python_m_pourkit_run_writes_what_it_is_asked(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = write_scene(tmp_path, SCENE.replace('glb = "end.glb"', 'png = "end.png"'))
    code = main(["run", str(path), "--seconds", "0.2", "--glb", str(tmp_path / "cli.glb"), "--mp4", str(tmp_path / "cli.mp4"), "--quiet"])
    assert code == 0
    out = capsys.readouterr().out
    assert "flask" in out and "ledger" in out
    for name in ("cli.mp4", "end.png", "cli.glb"):
        assert (tmp_path / name).stat().st_size > 0 and f"wrote {tmp_path / name}" in out
    bad = write_scene(tmp_path, SCENE.replace("hz = 50", "hz = -1"))
    assert main(["run", str(bad)]) == 2
    assert f"{bad}:{line_of(SCENE, 'hz = 50')}: output.hz" in capsys.readouterr().err


def test_the_page_s_copy_of_the_lab_scene_is_the_lab_file() -> None:
    # web/lab.js builds the lab for the browser from constants of its own (it cannot read TOML
    # without a parser): they must be the file's.
    js = (Path(__file__).resolve().parents[1] / "web" / "lab.js").read_text()

    def group(pattern: str) -> str:
        found = re.search(pattern, js)
        assert found, pattern
        return found[1]

    def constant(name: str) -> str:
        return group(rf"export const {name} = (.*);")

    def numbers(text: str) -> list[float]:
        return [float(x) for x in re.findall(r"-?\d+(?:\.\d+)?(?:e-?\d+)?", text)]

    spec = scene.lab_spec()
    (tap,) = spec.taps
    cup, beaker = spec.containers
    assert numbers(constant("TAP_POSITION")) == list(tap.keywords["position"])
    assert numbers(constant("TAP_SPEED")) == [tap.keywords["speed"]]
    assert numbers(constant("TAP_FLOW_RATE")) == [tap.keywords["flow_rate"]]
    assert numbers(constant("CUP")) == [cup.shape_args["radius"], cup.shape_args["height"]]
    assert numbers(constant("BEAKER")) == [*beaker.shape_args.values(), *beaker.keywords["position"]]
    assert numbers(group(r"cupPosition = (\[[^\]]*\])")) == list(cup.keywords["position"])
    assert numbers(group(r'name: "beaker",\s*color: (\[[^\]]*\])')) == list(beaker.keywords["color"])
    assert (cup.filter, beaker.filter) == ({}, {}) and "{ filter: true }" in js
    assert spec.output.seconds == scene.DURATION  # the run the shipped tracks were made for


REACTING = """
species = ["acid", "base", "salt"]

[[reactions]]
reactants = { acid = 1, base = 1 }
products = { salt = 1 }
rate_constant = 1e-2

[[containers]]
name = "beaker"
shape = "beaker"
radius = 0.045
height = 0.1
volume = 1e-4
species = { acid = 100.0, base = 140.0 }
"""


def test_reactions_in_a_scene_file_run_as_built_in_python(tmp_path: Path) -> None:
    path = tmp_path / "react.toml"
    path.write_text(REACTING)
    loaded = pourkit.load_scene(path)
    twin = pourkit.World()
    for name in ("acid", "base", "salt"):
        twin.add_species(name)
    twin.add_reaction({"acid": 1, "base": 1}, {"salt": 1}, rate_constant=1e-2)
    beaker = twin.add_container(pourkit.Beaker(0.045, 0.1), volume=1e-4, species={"acid": 100.0, "base": 140.0})
    for _ in range(60):
        loaded.world.step(1 / 60)
        twin.step(1 / 60)
    got = loaded.world.species_concentrations(loaded.containers["beaker"])
    assert got == twin.species_concentrations(beaker) and got["salt"] > 0


@pytest.mark.parametrize(
    ("old", "new", "where"),
    [
        ("rate_constant = 1e-2", "rate_constant = -1.0", "reactions[0].rate_constant"),
        ("rate_constant = 1e-2", "", "reactions[0].rate_constant"),
        ("products = { salt = 1 }", "products = { lye = 1 }", "reactions[0]"),
        ("products = { salt = 1 }", "products = 1", "reactions[0].products"),
    ],
)
def test_a_wrong_reaction_names_its_path(tmp_path: Path, old: str, new: str, where: str) -> None:
    path = tmp_path / "react.toml"
    path.write_text(REACTING.replace(old, new))
    with pytest.raises(pourkit.SceneError, match=re.escape(where)):
        pourkit.load_scene(path)
