"""Type stub of the compiled core (checked against the module by mypy's stubtest)."""

from __future__ import annotations  # pdoc executes the stub to read its types: forward references

import os
from collections.abc import Callable, Sequence
from typing import Any, Literal, Protocol, final, overload

import numpy as np
from numpy.typing import NDArray

__all__ = [
    "FORMAT_VERSION",
    "Cavity",
    "ContainerId",
    "ContainerState",
    "Ledger",
    "Mesh",
    "OneEuroFilter",
    "StepStats",
    "TapId",
    "UnitWarning",
    "World",
    "__version__",
    "render_image",
    "renderer_adapter",
]
__version__: str
#: The saved-world format this pourkit writes and the only one it loads (``World.save``).
FORMAT_VERSION: int

def renderer_adapter() -> str:
    """The adapter that draws (a GPU, or lavapipe on the CPU)."""

def render_image(
    world: World,
    position: _Vec3,
    target: _Vec3,
    fov_y_degrees: float,
    width: int,
    height: int,
    particle_size: float,
    background: _Rgba,
    graduations: float | None = None,
    meniscus: bool = False,
) -> NDArray[np.uint8]:
    """The world now as an (height, width, 4) RGBA8 image; ``graduations`` (m³) draws each
    container's marks, ``meniscus`` water's meniscus on the held liquid; see pourkit.render."""

_Vec3 = tuple[float, float, float] | list[float] | NDArray[np.floating]
_Rgba = tuple[float, float, float, float] | list[float] | NDArray[np.floating]
class _AsQuat(Protocol):
    """A rotation object that gives its (x, y, z, w) quaternion, e.g. SciPy's ``Rotation``."""

    def as_quat(self) -> Any: ...

_Quat = tuple[float, float, float, float] | list[float] | NDArray[np.floating] | _AsQuat

class UnitWarning(UserWarning):
    """A value that is allowed but so unusual it is likely a unit mistake (mL/s given as m³/s,
    cm as m, a scalar-first quaternion). Silence with
    ``warnings.filterwarnings('ignore', category=pourkit.UnitWarning)``."""
_Role = Literal["ground", "glass", "held_liquid", "stream", "droplets", "dense_particles", "marks"]
_Array = NDArray[np.floating] | NDArray[np.integer] | list[list[float]] | list[list[int]]

@final
class ContainerId:
    """A handle to a container of a world; valid in that world until the container is removed
    (another world refuses it with ``KeyError``)."""

    def __eq__(self, value: object, /) -> bool: ...
    def __hash__(self) -> int: ...

@final
class Cavity:
    """The shape of a container's cavity: a closed, watertight mesh (container frame, Y up
    when upright, bottom at y = 0) whose top faces are the opening."""

    @staticmethod
    def cup(radius: float, height: float, segments: int = 64) -> Cavity:
        """A cylinder cup; ``radius`` and ``height`` in [1e-4, 10] m, ``segments`` in [3, 65536]."""
    @staticmethod
    def beaker(radius: float, height: float, spout_depth: float = 0.005, segments: int = 64) -> Cavity:
        """A cup whose rim dips by ``spout_depth`` (in [0, height)) toward +x; sizes as ``cup``."""
    @staticmethod
    def cone(bottom_radius: float, top_radius: float, height: float, segments: int = 64) -> Cavity:
        """A truncated cone; ``top_radius`` and ``height`` in [1e-4, 10] m, ``bottom_radius`` in [0, 10] m."""
    @staticmethod
    def box(size: _Vec3) -> Cavity:
        """An open box; each side of ``size`` in [1e-4, 10] m."""
    @staticmethod
    def from_mesh(vertices: _Array, faces: _Array, opening: list[int] | None = None) -> Cavity:
        """Any closed, watertight, consistently oriented mesh; ``opening`` lists the faces of
        the opening (None: the faces at the top that face up). A bad mesh raises ValueError."""
    @staticmethod
    def from_trimesh(mesh: object, opening: list[int] | None = None) -> Cavity:
        """The same from a ``trimesh.Trimesh``."""
    @property
    def volume(self) -> float:
        """Volume of the cavity, m³."""
    def graduations(self, every: float) -> NDArray[np.float64]:
        """Graduation marks every ``every`` m³ (in [1e-9, 10]; at most 100,000 marks, else
        ``MemoryError``), upright: an (N, 2) float64 array of (volume m³, height m along +y in
        the container's frame) for each multiple of ``every`` up to the volume, each the height
        of the flat surface that holds it, exact for this shape."""
    def vertices(self) -> NDArray[np.float32]: ...
    def faces(self) -> NDArray[np.uint32]: ...
    def opening_faces(self) -> NDArray[np.uint32]: ...
    def rim(self) -> NDArray[np.float32]: ...

@final
class Mesh:
    """A triangle mesh the core made: positions (m), unit normals, linear RGBA per vertex,
    outward triangles. Each read-out is a fresh numpy array."""

    def positions(self) -> NDArray[np.float32]: ...
    def normals(self) -> NDArray[np.float32]: ...
    def colors(self) -> NDArray[np.float32]: ...
    def faces(self) -> NDArray[np.uint32]: ...
    @property
    def vertex_count(self) -> int: ...
    @property
    def face_count(self) -> int: ...
    @property
    def volume(self) -> float:
        """Enclosed volume, m³."""
    @property
    def is_closed(self) -> bool: ...

@final
class OneEuroFilter:
    """The One Euro filter for tracker jitter (Casiez et al., CHI 2012)."""

    def __new__(
        cls, min_cutoff: float | None = None, beta: float | None = None, derivative_cutoff: float | None = None
    ) -> OneEuroFilter: ...
    @property
    def min_cutoff(self) -> float: ...
    @property
    def beta(self) -> float: ...
    @property
    def derivative_cutoff(self) -> float: ...

@final
class TapId:
    """A handle to a tap of a world; valid in that world until the tap is removed (another world
    refuses it with ``KeyError``)."""

    def __eq__(self, value: object, /) -> bool: ...
    def __hash__(self) -> int: ...

@final
class Ledger:
    """Where a world's liquid is, m³: initial + emitted = held + falling + spilled."""

    @property
    def initial(self) -> float: ...
    @property
    def emitted(self) -> float: ...
    @property
    def held(self) -> float: ...
    @property
    def falling(self) -> float: ...
    @property
    def spilled(self) -> float: ...
    @property
    def reacted(self) -> float: ...
    @property
    def imbalance(self) -> float: ...
    @property
    def relative_imbalance(self) -> float: ...
    @property
    def held_by(self) -> dict[ContainerId, float]:
        """Volume held by each container, m³."""
    def __eq__(self, value: object, /) -> bool: ...

@final
class ContainerState:
    """One container now, as one frozen object: what it holds and how it moves. Every field is what
    the flat getter of the same name on ``World`` returns, as plain floats and tuples."""

    @property
    def name(self) -> str:
        """The name it was given."""
    @property
    def volume(self) -> float:
        """Held volume, m³."""
    @property
    def level(self) -> float:
        """World height of the free surface, m."""
    @property
    def capacity(self) -> float:
        """What it can hold at its current tilt, m³."""
    @property
    def mass(self) -> float:
        """Mass of the held liquid, kg."""
    @property
    def center_of_mass(self) -> tuple[float, float, float] | None:
        """Centre of mass of the held liquid in the world, m (None when empty)."""
    @property
    def liquid_force(self) -> tuple[float, float, float]:
        """Force the held liquid puts on it, N, world frame."""
    @property
    def surface_normal(self) -> tuple[float, float, float]:
        """Unit normal of the (sloshing) free surface in the world."""
    @property
    def slosh_frequency(self) -> float:
        """Natural frequency of the first sloshing mode, rad/s (0 when empty)."""
    @property
    def swirl_rate(self) -> float:
        """The liquid's spin about its axis, rad/s."""
    @property
    def color(self) -> tuple[float, float, float, float]:
        """Linear RGBA of the held liquid."""
    @property
    def position(self) -> tuple[float, float, float]:
        """Where it is, m."""
    @property
    def rotation(self) -> tuple[float, float, float, float]:
        """How it is turned, quaternion (x, y, z, w)."""
    @property
    def linear_velocity(self) -> tuple[float, float, float]:
        """Velocity of its origin over the last step, m/s."""
    @property
    def angular_velocity(self) -> tuple[float, float, float]:
        """Angular velocity over the last step, rad/s, world frame."""
    @property
    def fresh_volume(self) -> float:
        """Volume that arrived and has not mixed in yet, m³."""
    def __eq__(self, value: object, /) -> bool: ...

#: One event of ``World.events``: ``kind``, ``time`` (s) and the kind's fields.
_Event = dict[str, Any]
#: Where liquid came from in ``World.transfers``: a tap, a container, or set-up.
_Source = TapId | ContainerId | Literal["initial"]
#: Where liquid went: a container, or the ground.
_Sink = ContainerId | Literal["spilled"]

@final
class StepStats:
    """What one step did: particles and segments in flight after it, the volumes (m³) it
    emitted, spilled, caught, poured and splashed, and its events. Frozen; compared by value."""

    @property
    def key_particles(self) -> int:
        """Key particles in flight after the step."""
    @property
    def segments(self) -> int:
        """Segments (unbroken pieces of falling liquid) after the step."""
    @property
    def dense_particles(self) -> int:
        """Dense particles in flight after the step."""
    @property
    def droplets(self) -> int:
        """Splash droplets in flight after the step."""
    @property
    def emitted(self) -> float:
        """Volume the taps emitted during the step, m³."""
    @property
    def spilled(self) -> float:
        """Volume that reached the ground during the step, m³."""
    @property
    def caught(self) -> float:
        """Volume that joined liquid held in containers during the step, m³."""
    @property
    def poured(self) -> float:
        """Volume that left containers over their lips during the step, m³."""
    @property
    def splashes(self) -> int:
        """Impacts that threw droplets during the step."""
    @property
    def splashed(self) -> float:
        """Volume the splashes of the step threw, m³."""
    @property
    def break_ups(self) -> int:
        """Breaks of unfed segments into drops during the step (each adds a segment)."""
    @property
    def events(self) -> list[_Event]:
        """The events of the step (of all ``steps`` of one call), oldest first, as
        ``World.events`` gives them: dicts with ``kind``, ``time`` and the kind's fields."""
    def __eq__(self, value: object, /) -> bool: ...

@final
class World:
    """A scene of liquid: taps, falling liquid and the ground at ``ground_height``.

    Every method checks its arguments before it changes anything: a ``ValueError`` or
    ``KeyError`` leaves the world exactly as it was.

    Positions given (taps, containers, poses, tracks, cameras) are absolute, m, float64. The
    world computes relative to its ``origin`` (fixed by ``origin=`` or the first tap or container
    placed, rounded to whole metres; zero for a lab within 16 m of zero), so a lab 10 km out
    behaves as one at zero. Float64 read-outs (``pose``, ``center_of_mass``, ``level``,
    ``ContainerState``) are absolute; float32 arrays (particle positions, every mesh's
    vertices) are relative to ``origin`` (the glTF export puts it in a root node's translation).
    """

    def __new__(
        cls,
        *,
        model: Literal["key_particles", "dense_particles"] = "key_particles",
        gravity: _Vec3 = (0.0, -9.81, 0.0),
        origin: _Vec3 | None = None,
        ground_height: float = 0.0,
        join_distance: float = 0.02,
        delivery: Literal["continuous", "lumped"] = "continuous",
        particles_per_ml: float = 250.0,
        spread: float = 0.0,
        seed: int = 0,
        slosh: bool = True,
        slosh_damping: float = 0.02,
        swirl: bool = True,
        spin_up_time: float = 10.0,
        density: float = 1000.0,
        color_spread: bool = True,
        mixing_speed: float = 0.02,
        splash: bool = True,
        splash_threshold_speed: float = 1.0,
        splash_volume_fraction: float = 0.03,
        splash_droplet_volume: float = 5e-8,
        splash_max_droplets: int = 4,
        splash_speed_fraction: float = 0.3,
        splash_cone_slope: float = 0.6,
        break_up: bool = True,
        break_up_length: float = 9.02,
    ) -> World:
        """``gravity`` is m/s²; ``join_distance`` is D, m; ``delivery`` is how a landing
        stream of key particles hands its volume over (``'continuous'``: the part of the stream
        that crossed a surface in a step; ``'lumped'``: the seed paper's, a key particle's whole
        volume when it lands); ``spread`` is the random spread, m/s per √s (0: off); ``seed`` seeds it and the splashes.

        Held liquid sloshes (``slosh``: its first mode, damping ratio ``slosh_damping`` in
        [0, 10]) and swirls when spun (``swirl``: its spin follows the container's with time
        constant ``spin_up_time``, s); ``density`` (kg/m³) weighs it for the haptic read-outs.

        With ``color_spread``, liquid that arrives shows where it came in and mixes into the
        held body with time constant depth / ``mixing_speed`` (m/s); off, the mix shows at once.

        ``splash``: liquid landing on held liquid or the ground faster than
        ``splash_threshold_speed`` (m/s) throws up to ``splash_max_droplets`` droplets carrying
        ``splash_volume_fraction`` of it, each ``splash_droplet_volume`` m³ at the threshold
        speed (smaller as the impact is faster), at ``splash_speed_fraction`` of the impact speed
        in a cone of slope ``splash_cone_slope`` around up. ``break_up``: a segment no outlet
        feeds breaks where it is longer than ``break_up_length`` radii of its thread. ``origin``
        (m, absolute) is what the float32 read-outs are relative to (None: the first tap or
        container placed sets it). Every default is the core's (``World.defaults()``).

        Ranges (outside one, ``ValueError`` naming the keyword and the range): ``gravity``'s
        length [0, 100] m/s², ``ground_height`` [-1e5, 1e5] m, ``join_distance`` [1e-4, 1] m,
        ``particles_per_ml`` [1e-3, 1e6], ``spread`` [0, 10], ``slosh_damping`` [0, 10],
        ``spin_up_time`` [1e-3, 1e6] s, ``density`` [1, 1e5] kg/m³, ``mixing_speed`` [1e-6, 100]
        m/s, ``splash_threshold_speed`` [1e-3, 1000] m/s, ``splash_volume_fraction`` [0, 0.5],
        ``splash_droplet_volume`` [1e-12, 1e-3] m³, ``splash_max_droplets`` [1, 64],
        ``splash_speed_fraction`` [0, 2], ``splash_cone_slope`` [0, 10], ``break_up_length``
        [1, 1000]. At most 1,000,000 particles are in flight: past that, liquid waits in its
        outlet (the ledger stays exact)."""
    @staticmethod
    def defaults() -> dict[str, object]:
        """The core's default of every ``World()`` keyword (``WorldParams::default()``), by
        keyword: what a keyword left out takes. Returns a fresh dict."""
    @property
    def model(self) -> Literal["key_particles", "dense_particles"]: ...
    @property
    def slosh(self) -> bool: ...
    @property
    def slosh_damping(self) -> float: ...
    @property
    def swirl(self) -> bool: ...
    @property
    def spin_up_time(self) -> float:
        """Time constant of the liquid's spin-up and spin-down, s."""
    @property
    def density(self) -> float:
        """Density of held liquid, kg/m³."""
    @property
    def color_spread(self) -> bool: ...
    @property
    def mixing_speed(self) -> float:
        """Speed of the mixing, m/s: the time constant is the mean depth over it."""
    def add_species(self, name: str) -> int:
        """Registers a species (at most 8, names unique); returns its index."""
    def add_reaction(
        self,
        reactants: dict[str, float],
        products: dict[str, float],
        rate_constant: float,
        orders: dict[str, float] | None = None,
    ) -> int:
        """Adds a reaction among registered species, run from the next step on in every
        container's held liquid by mass-action kinetics; returns its index (at most 8).

        ``reactants`` and ``products`` map species names to stoichiometric coefficients
        ([0, 100]); the rate is ``rate_constant * prod(c[s] ** orders[s])`` over the reactants,
        amount per m³ per s, with ``orders`` (each [0, 4], at most 4 in all) by default the
        reactants' coefficients. ``rate_constant`` is in (m³/amount)^(order - 1)/s, [0, 1e12]:
        for concentrations in mol/m³, 1 L/(mol·s) is 1e-3. Example: ``world.add_reaction(
        {"acid": 1, "base": 1}, {"salt": 1}, rate_constant=1e-3)``. Raises ``KeyError`` for a
        species not registered, ``ValueError`` for a value outside its range or a reaction
        with no reactant or an order for a species that is not one; the world is unchanged."""
    @property
    def species(self) -> list[str]:
        """The registered species, in index order."""
    def species_concentrations(self, container: ContainerId) -> dict[str, float]:
        """Concentration of each species held, amount per m³."""
    def species_amounts(self, container: ContainerId) -> dict[str, float]:
        """Amount of each species held (concentration × volume)."""
    def species_ledger(self, name: str) -> Ledger:
        """Where the world's amount of species ``name`` is (a Ledger of amounts)."""
    def add_liquid(
        self,
        container: ContainerId,
        volume: float,
        color: _Rgba = ...,
        species: dict[str, float] | None = None,
    ) -> None:
        """Puts ``volume`` m³ of liquid straight into ``container`` at its surface's middle
        (counted as the ledgers' ``initial``)."""
    def fresh_volume(self, container: ContainerId) -> float:
        """Volume of recently arrived liquid not yet mixed in, m³ (display only)."""
    def shown_color(self, container: ContainerId) -> NDArray[np.float32]:
        """(4,) the colour the mixed body shows: the colour function's, else the mix less the
        fresh part."""
    def set_color_function(
        self, function: Callable[[dict[str, float]], tuple[float, float, float, float]] | None
    ) -> None:
        """Shows each container's liquid in ``function(concentrations)`` (r, g, b, a in [0, 1])
        instead of its RGB mix; called now and after each step for each container holding
        liquid whose concentrations changed, with the world free to read (``world.volume(c)``
        inside works). Display only. ``function`` must be callable, or ``None`` to show the RGB
        mix again; else ``TypeError`` and the old function stays. If it raises (or returns a
        bad colour), ``step`` raises that after the physics step completed, with no shown
        colour changed; the next step asks again."""
    @property
    def time(self) -> float:
        """Simulated time, s."""
    @property
    def join_distance(self) -> float:
        """D of the generation rule, m."""
    @property
    def delivery(self) -> Literal["continuous", "lumped"]:
        """How a landing stream of key particles hands its volume over: ``'continuous'`` (what
        crosses a surface in a step is the part of the stream that crossed it) or ``'lumped'``
        (the seed paper's: a key particle's whole volume when it lands)."""
    @property
    def dense_particle_volume(self) -> float:
        """Volume of one dense particle, m³."""
    @property
    def splash(self) -> bool:
        """Whether landing liquid splashes."""
    @property
    def break_up(self) -> bool:
        """Whether unfed segments break into drops."""
    def add_tap(
        self,
        position: _Vec3,
        direction: _Vec3 = ...,
        speed: float = 0.5,
        flow_rate: float = 30e-6,
        color: _Rgba = ...,
        open: bool = True,
        species: dict[str, float] | None = None,
    ) -> TapId:
        """Adds a tap at ``position`` (m) emitting ``flow_rate`` (m³/s) at ``speed`` (m/s).

        ``direction`` (default straight down) is normalised; ``color`` is linear RGBA in
        [0, 1] (default pale blue, alpha 0.5); ``species`` maps registered species to their
        concentration, amount per m³. Ranges: ``speed`` [0, 100] m/s, ``flow_rate`` [0, 0.01]
        m³/s, each concentration [0, 1e12]."""
    def remove_tap(self, tap: TapId) -> None:
        """Removes a tap; its falling liquid falls on, dense volume still in its outlet is released. An unknown tap raises KeyError."""
    def taps(self) -> list[TapId]:
        """The taps of the world, in the order they were added."""
    def set_tap_open(self, tap: TapId, open: bool) -> None:
        """Opens (``open=True``) or closes ``tap``: open, it emits ``flow_rate`` m³/s from the next
        step, starting a new segment; closed, what it emitted falls on."""
    def tap_position(self, tap: TapId) -> NDArray[np.float64]:
        """Where ``tap``'s mouth is: (3,) float64, m, absolute (where its stream starts)."""
    def tap_direction(self, tap: TapId) -> NDArray[np.float32]:
        """Which way ``tap`` points: (3,) float32, unit length, world frame (Y up)."""
    def tap_mouth_radius(self, tap: TapId) -> float:
        """Radius of ``tap``'s stream at its mouth, m, from continuity (pi r² speed = flow_rate,
        the speed taken at least 0.1 m/s)."""
    def reading(self, container: ContainerId, capillary_length: float = 0.00273, contact_angle: float = 0.0) -> float:
        """The volume a careful reader reads off ``container``'s graduations at eye level, m³: at
        the flat middle of the surface, below a wetting liquid's meniscus at the wall, above a
        non-wetting one's. It is the held volume less ``P * capillary_length**2 *
        cos(contact_angle)``, P the surface's perimeter (exact for a flat wall; within 1.6 % of
        the exact meniscus in a 20 mm cylinder, 0.01 % in a 40 mm one). ``capillary_length`` m in
        [0, 0.01] (water 2.73e-3, mercury 1.9e-3); ``contact_angle`` degrees in [0, 180] (water
        on clean glass 0, mercury about 140)."""
    def tap_mesh(self, tap: TapId, color: _Rgba = ...) -> Mesh:
        """``tap`` as it is drawn, local m (relative to ``origin``): a nozzle whose mouth is a short
        bore of the stream's radius around the outlet, an arm back towards -z and a post down to
        the ground, one ``color`` (linear RGBA in [0, 1]). The renderer's tap and the glTF
        export's are this mesh."""
    def is_open(self, tap: TapId) -> bool:
        """Whether ``tap`` is open."""
    def set_tap_flow_rate(self, tap: TapId, flow_rate: float) -> None:
        """Sets what ``tap`` emits, m³/s, in [0, 0.01] (0 emits nothing)."""
    def open(self, tap: TapId) -> None:
        """Deprecated: ``set_tap_open(tap, True)``."""
    def close(self, tap: TapId) -> None:
        """Deprecated: ``set_tap_open(tap, False)``."""
    def set_flow_rate(self, tap: TapId, flow_rate: float) -> None:
        """Deprecated: ``set_tap_flow_rate(tap, flow_rate)``."""
    def step(self, dt: float, steps: int = 1) -> StepStats:
        """Advances by ``dt`` seconds, in [1e-6, 1] (``ValueError`` naming ``dt`` outside; take a
        longer gap as several steps), ``steps`` times (default 1, at most 1e6): ``step(dt,
        steps=n)`` ends bit for bit where n calls of ``step(dt)`` do, with no Python between
        them. Returns what the steps did (volumes added up, counts after the last). Runs with the
        GIL released, so other Python threads (and other worlds) run meanwhile; the colour
        function, if set, is called after the last step, with the GIL."""
    @property
    def events(self) -> list[_Event]:
        """Every event the log keeps (the newest ``MAX_EVENTS``, 1,000,000), oldest first: dicts
        with ``kind`` (``"tap_opened"``, ``"tap_closed"``, ``"first_liquid"``, ``"poured"``,
        ``"spilled"``, ``"overflowed"``, ``"mark_crossed"``, ``"emptied"``), ``time`` (s) and the
        kind's fields (``tap``, ``container``, ``from``, ``into``, ``volume`` m³, ``mark``,
        ``rising``). ``from`` is a ``TapId``, a ``ContainerId`` or ``"initial"``."""
    def events_since(self, index: int) -> list[_Event]:
        """The events numbered ``index`` on (events are numbered from 0 in the order they
        happened, dropped ones included): ``events_since(n)`` after reading ``event_count`` n
        gives what happened since."""
    @property
    def event_count(self) -> int:
        """Events recorded since the world was made, dropped ones included."""
    @property
    def events_dropped(self) -> int:
        """Events dropped from the front of the log to keep it within its limit."""
    def transfers(self) -> dict[tuple[_Source, _Sink], float]:
        """Volume moved from each source to each destination since the world was made, m³:
        ``{(from, to): volume}`` with ``from`` a ``TapId``, a ``ContainerId`` or ``"initial"``
        and ``to`` a ``ContainerId`` or ``"spilled"``. It balances with the ledger: the values
        into ``"spilled"`` add up to its ``spilled``, those from ``"initial"`` to its
        ``initial``; what each source let go (``released()``) is what it delivered here plus
        what of it is still falling (``falling_by_source()``)."""
    def released(self) -> dict[_Source, float]:
        """Volume each source let go since the world was made, m³: ``{from: volume}`` (what a tap
        emitted, what a container poured, what was put in at set-up as ``"initial"``)."""
    def falling_by_source(self) -> dict[_Source, float]:
        """Volume falling now by the source it left, m³: ``{from: volume}``, the ledger's
        ``falling`` split."""
    def add_mark(self, container: ContainerId, volume: float) -> int:
        """Sets a mark at ``volume`` m³ on ``container`` (in [0, what its cavity holds]): each time
        its held volume rises to the mark or falls below it during a step, a
        ``"mark_crossed"`` event is recorded. Returns the mark's index among the container's
        marks (at most 256)."""
    def marks(self, container: ContainerId) -> list[float]:
        """The volumes of ``container``'s marks, m³, in the order they were added."""
    @property
    def key_particle_count(self) -> int:
        """Key particles in flight in segments (splash droplets not counted)."""
    @property
    def segment_count(self) -> int:
        """Segments of falling liquid (unbroken pieces of stream)."""
    @property
    def dense_particle_count(self) -> int:
        """Dense particles in flight (the dense-particle model; 0 in the key-particle one)."""
    @property
    def droplet_count(self) -> int:
        """Splash droplets in flight (not counted in ``key_particle_count``)."""
    @property
    def origin(self) -> tuple[float, float, float]:
        """(x, y, z), m: what the float32 positions (particles, meshes) are relative to. Fixed by
        ``World(origin=...)`` or the first tap or container placed (its position rounded to whole
        metres; zero within 16 m of zero); (0, 0, 0) until then."""
    def key_particle_positions(self) -> NDArray[np.float32]:
        """(K, 3) positions, m, segment by segment, head first (relative to ``origin``)."""
    def key_particle_velocities(self) -> NDArray[np.float32]:
        """(K, 3) velocities, m/s."""
    def key_particle_volumes(self) -> NDArray[np.float64]:
        """(K,) volumes, m³."""
    def key_particle_colors(self) -> NDArray[np.float32]:
        """(K, 4) linear RGBA."""
    def key_particle_segments(self) -> NDArray[np.uint64]:
        """(K,) id of the segment of each key particle."""
    def segment_ids(self) -> NDArray[np.uint64]:
        """(S,) ids of the segments, in the order their key particles are listed."""
    def droplet_positions(self) -> NDArray[np.float32]:
        """(M, 3) positions of the splash droplets, m, oldest first (relative to ``origin``)."""
    def droplet_velocities(self) -> NDArray[np.float32]:
        """(M, 3) velocities, m/s."""
    def droplet_volumes(self) -> NDArray[np.float64]:
        """(M,) volumes, m³ (counted as falling on the ledger)."""
    def droplet_colors(self) -> NDArray[np.float32]:
        """(M, 4) linear RGBA."""
    def dense_particle_positions(self) -> NDArray[np.float32]:
        """(N, 3) positions, m (relative to ``origin``)."""
    def dense_particle_volumes(self) -> NDArray[np.float64]:
        """(N,) volumes, m³."""
    def dense_particle_colors(self) -> NDArray[np.float32]:
        """(N, 4) linear RGBA."""
    @overload
    def save(self, path: None = None) -> bytes:
        """The whole state of the world as bytes (``path`` None), or written to the file ``path``
        (``str`` or ``os.PathLike``; returns None). :meth:`World.load` makes an equal world of
        them, which stepped alike stays equal bit for bit; :meth:`World.restore` puts this world
        back to them. The colour function (a Python callable) is not saved; the colours it
        last gave are. A file of another format version (``pourkit.FORMAT_VERSION``) is refused."""
    @overload
    def save(self, path: str | os.PathLike[str]) -> None:
        """Writes the saved world (see the overload above) to the file ``path``; returns None."""
    @staticmethod
    def load(data: bytes | bytearray | memoryview | str | os.PathLike[str]) -> World:
        """A world from ``data``: bytes that :meth:`World.save` returned, or the path of a file it
        wrote. A new world: it has its own handles (``taps()`` and ``containers()`` list them,
        in the same order and equal in their ids to the saved world's) and no colour function.
        Bytes that are not a saved world, corrupted or cut short, or of another format version
        raise ``ValueError`` (``data is not a saved world ...: why``)."""
    def restore(self, data: bytes | bytearray | memoryview | str | os.PathLike[str]) -> None:
        """Puts this world back to ``data`` (as :meth:`World.load` takes it): the same world, so
        its handles stay valid and name what they named when ``data`` was saved (give it only
        this world's own saves). The colour function stays set and is asked again. Bad ``data``
        raises as :meth:`World.load` does and leaves the world as it was."""
    def clone(self) -> World:
        """An independent copy of the world (cheap: containers share their cavities), with the
        same colour function. A new world: its handles are its own (see :meth:`World.load`)."""
    def __copy__(self) -> World:
        """``copy.copy``: :meth:`World.clone`."""
    def __deepcopy__(self, memo: Any) -> World:
        """``copy.deepcopy``: :meth:`World.clone` (the world owns all its state; the colour
        function, a Python callable, is shared, not copied)."""
    def __getstate__(self) -> bytes:
        """``pickle``: the saved bytes (:meth:`World.save`); unpickled, a new world as
        :meth:`World.load` makes, without a colour function."""
    def __setstate__(self, state: bytes) -> None:
        """``pickle``: the world put back to ``state`` (:meth:`World.restore`)."""
    def ledger(self) -> Ledger:
        """Where the world's liquid is, m³: initial + emitted = held + falling + spilled."""
    def add_container(
        self,
        cavity: Cavity,
        *,
        position: _Vec3 = ...,
        rotation: _Quat = ...,
        volume: float = 0.0,
        color: _Rgba = ...,
        species: dict[str, float] | None = None,
        name: str | None = None,
        filter: OneEuroFilter | None = None,
        max_extrapolation: float | None = None,
        holes: Sequence[tuple[_Vec3, _Vec3, float]] | None = None,
    ) -> ContainerId:
        """Adds a container of ``cavity`` (a shape: ``pourkit.Cup(...)`` and the like) at
        ``position`` (m) and ``rotation`` (quaternion x, y, z, w, scalar last; or a SciPy ``Rotation``; default identity) holding
        ``volume`` m³ of liquid of ``color``. ``filter`` smooths fed poses;
        ``max_extrapolation`` (s, default 0.05) is how long a late track is extrapolated.
        ``holes``: up to 4 round holes in its wall, each ``(centre, normal, radius)`` in the
        container's frame (m, outward, m), draining by the orifice law as their own streams."""
    def remove_container(self, container: ContainerId) -> None:
        """Removes a container; the liquid it held counts as spilled."""
    def containers(self) -> list[ContainerId]:
        """The containers of the world, in the order they were added."""
    def set_pose(self, container: ContainerId, position: _Vec3, rotation: _Quat = ...) -> None:
        """Moves the container to ``position`` (m, absolute) and ``rotation`` (quaternion x, y,
        z, w, scalar last, or a SciPy ``Rotation``) during the next step (fed samples are
        dropped); ``pose()`` reads the new pose after that step."""
    def feed_pose(self, container: ContainerId, time: float, position: _Vec3, rotation: _Quat = ...) -> None:
        """Feeds one timestamped tracker sample (``time`` s, ``position`` m, ``rotation``
        quaternion x, y, z, w or a SciPy ``Rotation``); the world interpolates to its step
        times."""
    def feed_track(self, container: ContainerId, track: NDArray[np.float64]) -> None:
        """Feeds a (T, 8) track: rows t, x, y, z, qx, qy, qz, qw (scalar last; see
        pourkit.load_track_csv); any real dtype, a list of rows or a non-contiguous array."""
    def container(self, container: ContainerId) -> ContainerState:
        """``container`` now as one frozen ``ContainerState``: volume, level, capacity, mass, centre
        of mass, liquid force, surface normal, slosh frequency, swirl rate, colour, pose and
        velocity, fresh volume (each what the flat getter of that name returns)."""
    def container_name(self, container: ContainerId) -> str:
        """The name ``container`` was given (default ``container N``)."""
    def volume(self, container: ContainerId) -> float:
        """Held volume, m³."""
    def level(self, container: ContainerId) -> float:
        """World height of the free surface, m."""
    def capacity(self, container: ContainerId) -> float:
        """What it can hold at its current tilt, m³."""
    def mass(self, container: ContainerId) -> float:
        """Mass of the held liquid, kg."""
    def center_of_mass(self, container: ContainerId) -> NDArray[np.float64] | None:
        """(3,) centre of mass of the held liquid in the world, m, float64, absolute (None when empty)."""
    def liquid_force(self, container: ContainerId) -> NDArray[np.float32]:
        """(3,) force the held liquid puts on its container, N, world frame: its weight less its
        mass times its centre of mass's acceleration over the last step (slosh included)."""
    def surface_normal(self, container: ContainerId) -> NDArray[np.float32]:
        """(3,) unit normal of the (sloshing) free surface in the world."""
    def slosh_frequency(self, container: ContainerId) -> float:
        """Natural frequency of the first sloshing mode now, rad/s (0 when empty)."""
    def swirl_rate(self, container: ContainerId) -> float:
        """The liquid's spin about the container's axis, rad/s."""
    def color(self, container: ContainerId) -> NDArray[np.float32]:
        """(4,) linear RGBA of the held liquid."""
    def pose(self, container: ContainerId) -> tuple[NDArray[np.floating], NDArray[np.float32]]:
        """(position (3,) float64, absolute, rotation (4,) x, y, z, w)."""
    def velocity(self, container: ContainerId) -> tuple[NDArray[np.float32], NDArray[np.float32]]:
        """(linear m/s, angular rad/s) over the last step."""
    def stream_meshes(self, sides: int = 12, rings_between: int = 4, cap_rings: int = 3) -> list[tuple[int, Mesh]]:
        """The envelope of each segment of falling liquid: (segment id, closed mesh). ``sides``
        in [3, 256], ``rings_between`` and ``cap_rings`` in [0, 64]; more than 2**23 vertices
        raises ``MemoryError``."""
    def droplet_mesh(self, sides: int = 12, cap_rings: int = 3) -> Mesh:
        """Every splash droplet as one mesh: each a closed round drop of its volume."""
    def liquid_mesh(
        self,
        container: ContainerId,
        surface_spacing: float = 0.005,
        meniscus: bool = False,
        capillary_length: float = 0.00273,
        contact_angle: float = 0.0,
    ) -> Mesh:
        """The held liquid as a closed mesh, world coordinates; ``surface_spacing`` in [1e-4, 10] m.
        With ``meniscus=True`` the surface curves at the wall by the closed-form meniscus of a
        liquid of ``capillary_length`` m (in [0, 0.01]) meeting it at ``contact_angle`` degrees
        (in [0, 180]: water 0, concave; mercury about 140, convex), its edges no longer than half
        the capillary length, and the mesh still holds the volume."""
    def graduation_mesh(
        self,
        container: ContainerId,
        every: float,
        thickness: float = 0.002,
        length: float = 0.006,
        width: float = 0.0004,
        color: _Rgba = ...,
        local: bool = False,
    ) -> Mesh:
        """The graduation marks every ``every`` m³ (in [1e-9, 10]; at most 100,000) as one closed
        mesh: a dark band ``width`` m tall on the outer surface of a glass ``thickness`` m thick at
        each of ``Cavity.graduations``' heights, minor marks ``length`` m long (every 5th 1.5
        times, every 10th twice), centred where the wall faces +z in the container's frame.
        World coordinates, or the container's own with ``local=True``; ``length`` and ``width``
        in [1e-5, 1] m."""
    def glass_mesh(
        self, container: ContainerId, thickness: float = 0.002, color: _Rgba = ..., local: bool = False
    ) -> Mesh:
        """The container's wall as a closed mesh (world coordinates, or its own with local=True);
        ``thickness`` in [1e-5, 1] m."""
    def scene_meshes(
        self,
        *,
        ground: bool = True,
        glass: bool = True,
        liquid: bool = True,
        ground_centre: tuple[float, float] | list[float] | NDArray[np.floating] = ...,
        ground_size: float = 4.0,
        glass_thickness: float = 0.002,
        glass_color: _Rgba = ...,
        surface_spacing: float = 0.005,
        sides: int = 12,
        rings_between: int = 4,
        cap_rings: int = 3,
        particle_radius: float = 0.00125,
        graduations: float | None = None,
        meniscus: bool = False,
        capillary_length: float = 0.00273,
        contact_angle: float = 0.0,
    ) -> list[tuple[str, _Role, Mesh]]:
        """The scene now, assembled once in the core for the renderer and glTF export: (name,
        role, mesh) for the ground (``ground``), each container's glass (``<name> glass``) and
        held liquid (``<name> liquid``), each segment's stream (``stream <id>``), the splash
        droplets (``droplets``) and the dense particles (``particles``, spheres of
        ``particle_radius`` m). ``ground``, ``glass`` and ``liquid`` say what to draw;
        ``graduations`` (m³) adds each container's marks (``<name> marks``, role ``marks``, as
        ``graduation_mesh``), ``meniscus`` the meniscus on the held liquid (as ``liquid_mesh``).
        World coordinates; empty meshes are left out."""
    def dense_particle_spheres(self, radius: float = 0.00125, subdivisions: int = 1) -> Mesh:
        """Dense particles as closed spheres of ``radius`` (m, in [1e-5, 1]), icospheres of
        ``subdivisions`` in [0, 6]; more than 2**23 vertices in all raises ``MemoryError``."""
    def dense_particle_billboards(self, camera: _Vec3, size: float = 0.0025) -> Mesh:
        """Dense particles as camera-facing squares of side ``size`` (m, in [1e-5, 1]); more
        than 2**23 vertices raises ``MemoryError``."""
