"""Colour spread and species from Python: the species API, the colour function, its errors."""

from __future__ import annotations

import numpy as np
import pytest

import pourkit
from conftest import snapshot

ML = pourkit.ML
CLEAR = (0.9, 0.9, 0.9, 0.3)
PINK = (1.0, 0.3, 0.6, 0.6)


def indicator(c: dict[str, float]) -> tuple[float, float, float, float]:
    """Phenolphthalein-like: pink while base exceeds acid, colourless otherwise."""
    return PINK if c["base"] > c["acid"] else CLEAR


def lab() -> tuple[pourkit.World, pourkit.ContainerId]:
    """A beaker of 50 mL of dilute base with indicator, at rest."""
    world = pourkit.World()
    for name in ("acid", "base", "indicator"):
        world.add_species(name)
    beaker = world.add_container(
        pourkit.Beaker(radius=0.045, height=0.1),
        volume=50 * ML,
        color=CLEAR,
        species={"base": 100.0, "indicator": 1.0},
    )
    return world, beaker


def test_spread_parameters_read_back_and_are_checked() -> None:
    world = pourkit.World()
    assert (world.color_spread, world.mixing_speed) == (True, 0.02)
    assert not pourkit.World(color_spread=False).color_spread
    with pytest.raises(ValueError, match="mixing_speed"):
        pourkit.World(mixing_speed=0.0)


def test_species_are_conserved_from_a_tap_into_a_cup() -> None:
    world = pourkit.World()
    assert world.add_species("acid") == 0
    assert world.species == ["acid"]
    cup = world.add_container(pourkit.Cup(radius=0.04, height=0.1), position=(0.0, 0.05, 0.0))
    world.add_tap((0.0, 0.35, 0.0), species={"acid": 100.0})
    for _ in range(120):
        world.step(1 / 60)
        assert world.species_ledger("acid").relative_imbalance < 1e-12
    ledger = world.species_ledger("acid")
    assert ledger.emitted == pytest.approx(100.0 * 60e-6, rel=1e-12)
    held = world.species_amounts(cup)["acid"]
    assert held == ledger.held_by[cup] and held > 0.0
    assert world.species_concentrations(cup)["acid"] == pytest.approx(100.0, rel=1e-12)


def test_unknown_species_and_bad_concentrations_change_nothing(busy_world: pourkit.World) -> None:
    world = busy_world
    world.add_species("acid")
    cup = world.add_container(pourkit.Cup(radius=0.04, height=0.1), position=(1.0, 0.05, 0.0))
    before = snapshot(world)
    with pytest.raises(KeyError, match="base"):
        world.add_tap((0.0, 0.35, 0.0), species={"base": 1.0})
    with pytest.raises(KeyError):
        world.species_ledger("base")
    with pytest.raises(ValueError, match="species"):
        world.add_tap((0.0, 0.35, 0.0), species={"acid": -1.0})
    with pytest.raises(ValueError, match="species"):
        world.add_liquid(cup, 1 * ML, species={"acid": float("nan")})
    with pytest.raises(ValueError, match="already"):
        world.add_species("acid")
    assert snapshot(world) == before
    assert world.species_amounts(cup) == {"acid": 0.0}


def test_an_indicator_turns_colourless_when_acid_exceeds_base() -> None:
    world, beaker = lab()
    world.set_color_function(indicator)
    assert tuple(world.shown_color(beaker)) == pytest.approx(PINK)
    world.add_liquid(beaker, 10 * ML, color=CLEAR, species={"acid": 400.0})
    world.step(1 / 60)
    # 5e-3 base against 4e-3 acid: still pink.
    assert tuple(world.shown_color(beaker)) == pytest.approx(PINK)
    world.add_liquid(beaker, 10 * ML, color=CLEAR, species={"acid": 400.0})
    world.step(1 / 60)
    assert tuple(world.shown_color(beaker)) == pytest.approx(CLEAR)
    amounts = world.species_amounts(beaker)
    assert amounts["acid"] == pytest.approx(8e-3, rel=1e-12)
    assert amounts["base"] == pytest.approx(5e-3, rel=1e-12)
    for _ in range(60 * 60):
        world.step(1 / 60)
    colors = world.liquid_mesh(beaker).colors()
    assert np.allclose(colors, CLEAR), "mixed: the whole body shows the function's colour"
    world.set_color_function(None)
    assert tuple(world.shown_color(beaker)) == pytest.approx(tuple(world.color(beaker)))


def test_a_failing_colour_function_raises_from_step_after_the_physics_step() -> None:
    world, beaker = lab()
    world.set_color_function(indicator)
    calls: list[dict[str, float]] = []

    def broken(c: dict[str, float]) -> tuple[float, float, float, float]:
        calls.append(c)
        raise RuntimeError("no colour for you")

    with pytest.raises(RuntimeError):
        world.set_color_function(broken)
    world.add_liquid(beaker, 20 * ML, species={"acid": 400.0})
    with pytest.raises(RuntimeError, match="no colour"):
        world.step(1 / 60)
    assert world.time == pytest.approx(1 / 60), "the physics step completed"
    assert tuple(world.shown_color(beaker)) == pytest.approx(PINK), "no colour changed"
    assert len(calls) == 2 and calls[1]["acid"] > 0.0
    with pytest.raises(ValueError):
        world.set_color_function(lambda c: (2.0, 0.0, 0.0, 1.0))
    assert tuple(world.shown_color(beaker)) == pytest.approx(PINK), "a bad colour is not set"


def test_bad_colour_function_results_raise_value_error() -> None:
    world, _ = lab()
    with pytest.raises(ValueError, match=r"\[0, 1\]"):
        world.set_color_function(lambda c: (2.0, 0.0, 0.0, 1.0))


def test_the_dose_shows_first_where_it_came_in_then_mixes() -> None:
    world = pourkit.World()
    cup = world.add_container(
        pourkit.Cup(radius=0.04, height=0.1), position=(0.0, 0.05, 0.0), volume=100 * ML, color=(0, 0, 1, 0.5)
    )
    world.add_liquid(cup, 20 * ML, color=(1, 0, 0, 0.5))
    world.step(1 / 60)
    assert world.fresh_volume(cup) > 19 * ML
    colors = world.liquid_mesh(cup, surface_spacing=0.002).colors()
    assert colors[:, 0].max() > 0.8 and colors[:, 0].min() < 0.05
    for _ in range(60 * 60):
        world.step(1 / 60)
    assert world.fresh_volume(cup) == 0.0
    mixed = world.liquid_mesh(cup).colors()
    assert np.array_equal(mixed, np.broadcast_to(world.color(cup), mixed.shape)), "exactly the mix"
    assert world.color(cup)[0] == pytest.approx(20 / 120, abs=1e-6)
