"""Saved worlds from Python: ``World.save``/``load``/``restore``, ``clone``, ``copy`` and
``pickle``. A world saved at a random step of the lab scene (every feature on) and loaded in a
new process steps on bit for bit as the original does; bytes that are not a saved world raise
``ValueError`` and change nothing."""

from __future__ import annotations

import copy
import pickle
import random
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import snapshot
from hypothesis import given, settings
from hypothesis import strategies as st

import pourkit
from pourkit.scene import lab_scene

TESTS = Path(__file__).parent
FRAMES = 600


def indicator(concentrations: dict[str, float]) -> tuple[float, float, float, float]:
    """A colour from the species: red with acid, blue without."""
    acid = min(concentrations.get("acid", 0.0) / 100.0, 1.0)
    return (acid, 0.2, 1.0 - acid, 0.6)


def lab_with_everything() -> tuple[pourkit.World, list[float]]:
    """The lab scene with random spread, two species, a dose, a hole, a shown colour from a
    colour function, and frame times that vary; and those frame times."""
    lab = lab_scene(spread=0.05, seed=3, particles_per_ml=50.0)
    world = lab.world
    world.add_species("acid")
    world.add_species("indicator")
    world.remove_tap(lab.tap)
    world.add_tap((0.0, 0.35, 0.0), speed=0.3, flow_rate=30 * pourkit.ML, species={"acid": 100.0})
    world.add_container(
        pourkit.Cup(radius=0.03, height=0.08),
        position=(-0.3, 0.0, 0.0),
        name="leaky",
        volume=60 * pourkit.ML,
        species={"indicator": 0.5},
        holes=[((0.03, 0.01, 0.0), (1.0, 0.0, 0.0), 0.002)],
    )
    world.add_liquid(lab.beaker, 10 * pourkit.ML, color=(0.9, 0.2, 0.1, 0.6), species={"indicator": 2.0})
    world.set_color_function(indicator)
    rng = random.Random(16)
    return world, [rng.uniform(1 / 144, 1 / 30) for _ in range(2 * FRAMES)]


CHILD = """
import pickle, sys
sys.path.insert(0, {tests!r})
from conftest import snapshot
from test_save import indicator
import pourkit
world = pourkit.World.load({saved!r})
world.set_color_function(indicator)
for dt in {frames!r}:
    world.step(dt)
with open({out!r}, "wb") as f:
    pickle.dump((snapshot(world), world.save()), f)
"""


@pytest.mark.parametrize("seed", [1, 2])
def test_a_world_restored_in_a_new_process_steps_on_bit_for_bit(tmp_path: Path, seed: int) -> None:
    world, frames = lab_with_everything()
    at = random.Random(seed).randrange(0, FRAMES)
    for dt in frames[:at]:
        world.step(dt)
    saved = tmp_path / "lab.pourkit"
    assert world.save(saved) is None
    out = tmp_path / "child.pickle"
    code = CHILD.format(tests=str(TESTS), saved=str(saved), frames=frames[at : at + FRAMES], out=str(out))
    subprocess.run([sys.executable, "-c", code], check=True, timeout=300)
    for dt in frames[at : at + FRAMES]:
        world.step(dt)
    with out.open("rb") as f:
        child_snapshot, child_bytes = pickle.load(f)
    assert child_snapshot == snapshot(world), f"saved at step {at}"
    assert child_bytes == world.save(), f"saved at step {at}"
    assert world.ledger().held > 0 and world.ledger().spilled > 0


def stepped(world: pourkit.World, n: int = 60) -> pourkit.World:
    for _ in range(n):
        world.step(1 / 60)
    return world


@pytest.fixture
def busy() -> pourkit.World:
    world, frames = lab_with_everything()
    for dt in frames[:300]:
        world.step(dt)
    return world


@pytest.mark.parametrize(
    "copier",
    [
        pourkit.World.clone,
        copy.copy,
        copy.deepcopy,
        lambda w: pickle.loads(pickle.dumps(w)),
        lambda w: pourkit.World.load(w.save()),
    ],
    ids=["clone", "copy", "deepcopy", "pickle", "load"],
)
def test_copies_are_equal_and_independent(busy: pourkit.World, copier: object) -> None:
    assert callable(copier)
    twin = copier(busy)
    assert isinstance(twin, pourkit.World) and twin is not busy
    assert twin.save() == busy.save() and snapshot(twin) == snapshot(busy)
    before = busy.save()
    stepped(twin, 10)
    assert busy.save() == before, "stepping the copy changed the original"
    stepped(busy, 10)
    twin.set_color_function(indicator)  # pickle and load bring none (a clone has it already)
    stepped(twin, 50)
    stepped(busy, 50)
    assert twin.save() == busy.save() and snapshot(twin) == snapshot(busy)


def test_the_colour_function_is_kept_by_clone_and_not_by_pickle(busy: pourkit.World) -> None:
    calls: list[int] = []

    def counting(concentrations: dict[str, float]) -> tuple[float, float, float, float]:
        calls.append(1)
        return indicator(concentrations)

    busy.set_color_function(counting)

    def dosed(world: pourkit.World) -> pourkit.World:
        """The world after a dose that changes the beaker's mix, and a step."""
        world.add_liquid(world.containers()[1], 1 * pourkit.ML, species={"acid": 50.0})
        return stepped(world, 1)

    calls.clear()
    dosed(busy.clone())
    assert calls, "the clone's step did not call the colour function"
    calls.clear()
    unpickled = pickle.loads(pickle.dumps(busy))
    dosed(pickle.loads(pickle.dumps(busy)))
    assert not calls
    beaker = unpickled.containers()[1]
    assert unpickled.shown_color(beaker).tobytes() == busy.shown_color(busy.containers()[1]).tobytes()


def test_handles_survive_a_restore_and_copies_have_their_own(busy: pourkit.World) -> None:
    cup = busy.containers()[0]
    saved = busy.save()
    volume = busy.volume(cup)
    stepped(busy, 30)
    busy.restore(saved)
    assert busy.volume(cup) == volume and busy.save() == saved
    twin = busy.clone()
    with pytest.raises(KeyError, match="belongs to another world"):
        twin.volume(cup)
    assert [repr(c) for c in twin.containers()] == [repr(c) for c in busy.containers()]
    assert [repr(t) for t in twin.taps()] == [repr(t) for t in busy.taps()]


def test_save_and_load_take_paths_and_refuse_other_types(busy: pourkit.World, tmp_path: Path) -> None:
    path = tmp_path / "world.bin"
    busy.save(path)
    assert path.read_bytes() == busy.save()
    for data in (path, str(path), busy.save(), bytearray(busy.save()), memoryview(busy.save())):
        assert pourkit.World.load(data).save() == busy.save()
    with pytest.raises(TypeError, match="data must be bytes"):
        pourkit.World.load(12)  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="path must be a str or os.PathLike"):
        busy.save(12)  # type: ignore[call-overload]
    with pytest.raises(FileNotFoundError):
        pourkit.World.load(tmp_path / "missing.bin")
    assert pourkit.FORMAT_VERSION >= 1


def test_another_format_version_is_refused_by_name(busy: pourkit.World) -> None:
    data = bytearray(busy.save())
    data[8:12] = (pourkit.FORMAT_VERSION + 1).to_bytes(4, "little")
    with pytest.raises(ValueError, match=f"saved in format version {pourkit.FORMAT_VERSION + 1}"):
        pourkit.World.load(bytes(data))
    with pytest.raises(ValueError, match="does not start as a saved pourkit world"):
        pourkit.World.load(b"not a world")


SAVED: list[bytes] = []


def saved_lab() -> bytes:
    """The busy lab scene's bytes, made once for every example."""
    if not SAVED:
        world, frames = lab_with_everything()
        for dt in frames[:200]:
            world.step(dt)
        SAVED.append(world.save())
    return SAVED[0]


@st.composite
def mutations(draw: st.DrawFn) -> bytes:
    """The saved lab scene with bytes flipped, overwritten, inserted or removed, or cut short."""
    data = bytearray(saved_lab())
    for _ in range(draw(st.integers(1, 4))):
        kind = draw(st.sampled_from(["flip", "set", "insert", "remove", "cut"]))
        at = draw(st.integers(0, len(data) - 1))
        if kind == "flip":
            data[at] ^= draw(st.integers(1, 255))
        elif kind == "set":
            data[at] = (data[at] + draw(st.integers(1, 255))) % 256
        elif kind == "insert":
            data[at:at] = draw(st.binary(min_size=1, max_size=16))
        elif kind == "remove":
            del data[at : at + draw(st.integers(1, 64))]
        else:
            del data[at:]
        if not data:
            break
    return bytes(data)


@settings(max_examples=150, deadline=None, derandomize=True, database=None)
@given(mutations())
def test_mutated_bytes_raise_only_the_documented_error_and_change_nothing(data: bytes) -> None:
    if data == saved_lab():
        return  # the edits undid each other
    world = pourkit.World.load(saved_lab())
    before = world.save()
    with pytest.raises(ValueError, match="^data is not a saved world this pourkit can load: "):
        pourkit.World.load(data)
    with pytest.raises(ValueError, match="^data is not a saved world this pourkit can load: "):
        world.restore(data)
    assert world.save() == before
