"""Reactions in held liquid from Python: the closed-form solution of a rate law at any frame rate,
what the stoichiometry conserves, the species' ledgers, and refusals that leave the world as it
was."""

from __future__ import annotations

import math

import pytest

import pourkit


def _beaker(acid: float, base: float, k: float) -> tuple[pourkit.World, pourkit.ContainerId]:
    world = pourkit.World()
    for name in ("acid", "base", "salt"):
        world.add_species(name)
    world.add_reaction({"acid": 1, "base": 1}, {"salt": 1}, rate_constant=k)
    beaker = world.add_container(
        pourkit.Beaker(0.045, 0.1), volume=100 * pourkit.ML, species={"acid": acid, "base": base}
    )
    return world, beaker


@pytest.mark.parametrize("hz", [30, 60, 144])
def test_a_neutralisation_follows_its_rate_law_at_any_frame_rate(hz: int) -> None:
    a0, b0, k = 100.0, 140.0, 1e-2  # mol/m³ and m³/(mol·s)
    world, beaker = _beaker(a0, b0, k)
    for _ in range(5 * hz):
        world.step(1 / hz)
    c = world.species_concentrations(beaker)
    d = b0 - a0
    want = a0 * d / (b0 * math.exp(d * k * world.time) - a0)
    assert c["acid"] == pytest.approx(want, abs=1e-6 * a0)
    assert c["acid"] + c["salt"] == pytest.approx(a0, abs=1e-12 * a0)
    for name in ("acid", "base", "salt"):
        assert world.species_ledger(name).relative_imbalance < 1e-12
    salt = world.species_ledger("salt")
    assert salt.reacted == pytest.approx(salt.held, rel=1e-12)
    assert world.ledger().reacted == 0.0


def test_orders_other_than_the_coefficients() -> None:
    # Zeroth order in the base: da/dt = -k a, an exponential.
    world, beaker = _beaker(50.0, 80.0, 0.0)
    world.add_reaction({"acid": 1, "base": 1}, {"salt": 1}, rate_constant=0.5, orders={"acid": 1, "base": 0})
    for _ in range(120):
        world.step(1 / 60)
    c = world.species_concentrations(beaker)
    assert c["acid"] == pytest.approx(50.0 * math.exp(-0.5 * 2.0), abs=1e-6 * 50.0)


@pytest.mark.parametrize(
    ("kwargs", "error", "names"),
    [
        ({"reactants": {"lye": 1}, "products": {}, "rate_constant": 1.0}, KeyError, "lye"),
        ({"reactants": {}, "products": {"salt": 1}, "rate_constant": 1.0}, ValueError, "reactant"),
        ({"reactants": {"acid": 1}, "products": {}, "rate_constant": -1.0}, ValueError, "rate_constant"),
        ({"reactants": {"acid": 1}, "products": {}, "rate_constant": 1e13}, ValueError, "rate_constant"),
        ({"reactants": {"acid": -1}, "products": {}, "rate_constant": 1.0}, ValueError, "reactants"),
        ({"reactants": {"acid": 1}, "products": {"salt": 101}, "rate_constant": 1.0}, ValueError, "products"),
        ({"reactants": {"acid": 1}, "products": {}, "rate_constant": 1.0, "orders": {"acid": 5}}, ValueError, "orders"),
        ({"reactants": {"acid": 1}, "products": {}, "rate_constant": 1.0, "orders": {"salt": 1}}, ValueError, "order"),
        ({"reactants": {"acid": 3, "base": 2}, "products": {}, "rate_constant": 1.0}, ValueError, "4"),
        ({"reactants": {"acid": "one"}, "products": {}, "rate_constant": 1.0}, TypeError, "reactants"),
        ({"reactants": [("acid", 1)], "products": {}, "rate_constant": 1.0}, TypeError, "reactants"),
        ({"reactants": {"acid": 1}, "products": {}, "rate_constant": "fast"}, TypeError, "rate_constant"),
    ],
)
def test_bad_reactions_are_refused_and_change_nothing(
    kwargs: dict[str, object], error: type[Exception], names: str
) -> None:
    world, beaker = _beaker(10.0, 10.0, 1.0)
    before = world.species_concentrations(beaker)
    with pytest.raises(error, match=names):
        world.add_reaction(**kwargs)  # type: ignore[arg-type]
    world.step(1.0)
    twin, twin_beaker = _beaker(10.0, 10.0, 1.0)
    twin.step(1.0)
    assert world.species_concentrations(beaker) == twin.species_concentrations(twin_beaker)
    assert before["acid"] == 10.0


def test_a_species_used_up_in_a_step_ends_at_zero_and_the_world_saves() -> None:
    # A neutralisation 1e7 times faster than a second uses up the base within one frame.
    world, beaker = _beaker(100.0, 50.0, 1e5)
    world.step(1 / 60)
    c = world.species_concentrations(beaker)
    assert min(c.values()) >= 0.0 and c["base"] < 1e-6
    assert c["acid"] + c["salt"] == pytest.approx(100.0, abs=1e-12 * 100.0)
    loaded = pourkit.World.load(world.save())
    assert loaded.species_concentrations(loaded.containers()[0]) == c
