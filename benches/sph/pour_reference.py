"""SPH reference pours from a tilted cup, made with SPlisHSPlasH (DFSPH, volume-map boundaries).

Nobody on the pourkit team wrote this simulator: these runs are the outside reference that
`compare.py` and `tests/test_sph_reference.py` hold pourkit's lip and outflow model against.

What it needs: Python 3.11 and the packages of `benches/sph/requirements.txt` (pysplishsplash,
numpy) in a virtual environment made with ``--copies``, so that the interpreter's real executable
lies in the venv's ``bin/``, where the wheel installs the ``resources/`` folder that SPlisHSPlasH
looks for beside its executable::

    python3 -m venv --copies benches/sph/.venv
    benches/sph/.venv/bin/pip install -r benches/sph/requirements.txt

How to run it (from the repository root; on the 2-core development machine a run takes 10 s to
15 min, plus 1 to 5 min the first time to build the vessel's volume map; see README.md)::

    benches/sph/.venv/bin/python benches/sph/pour_reference.py --scene cup45 --radius 0.002
    benches/sph/.venv/bin/python benches/sph/pour_reference.py --scene gap --radius 0.002 --gap 0
    benches/sph/run_study.sh        # every run behind benches/sph/results/

It prints a progress line every ``--progress`` seconds and the summary at the end.

Scenes (SI units, Y up, gravity -9.81, the floor plane at y = 0):

- ``cup45`` / ``cup120``: a cylinder cup, inner radius 40 mm, inner height 120 mm, 400 mL of water
  at rest, its inner bottom at y = 0.3 m; tilted about the horizontal axis (along z) through its
  lip (the rim point on the pouring side, +x) at 45 or 120 deg/s from 0 to 130 deg, then held.
- ``bowl45``: a flared bowl (a truncated cone, bottom radius 50 mm, top radius 75 mm, inner
  height 60 mm), 400 mL, tilted likewise at 45 deg/s.
- ``gap``: the cup upright for 0.6 s; measures how far SPH water stays off the walls (see
  "wall gap" below) and prints it.

The wall gap: SPH water keeps about a particle's size off a wall (measured: 1.43 r off the side
wall and 1.51 r off the bottom at r = 3 mm, ``--scene gap --gap 0``). Every run therefore grows
the simulated cavity by ``--gap`` (default ``GAP_RADII`` = 1.45 particle radii): radius + gap,
bottom - gap, rim top - gap, so that the liquid body SPH simulates has the nominal vessel's shape
and the lip, where the water leaves, sits where the nominal lip is. The ``gap`` scene on the
grown cavity measures what is left (a few tenths of a millimetre).

Output (``--out``, default ``benches/sph/results``): ``<scene>_r<radius in 0.1 mm>.json`` with
the per-run summary and the time series sampled every ``--sample`` seconds (time, tilt angle,
held volume, outflow rate), and the landing point on the floor binned in time. No particle dumps.

Measures: held volume = fluid particles inside the cavity (in the cup's own frame) times the
particle volume; outflow = -d(held)/dt as a centred difference over ``--window`` seconds (default
0.05); landing point = the mean (x, z) where particles cross the floor plane (y = 0, interpolated
inside the step), binned by ``--bin`` seconds, each bin weighted by its volume. Particles that
cross the floor are taken out of the simulation (parked far away, inactive), so no puddle costs
time and none splashes back.
"""

from __future__ import annotations

import argparse
import ctypes
import ctypes.util
import json
import math
import os
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

HERE = Path(__file__).resolve().parent
G = 9.81
FLOOR_Y = 0.0
BASE_Y = 0.3  # the cup's inner bottom above the floor (m)

# The wall gap in particle radii: ``--scene gap --gap 0`` at r = 3 mm measured 1.43 r off the
# side wall and 1.51 r off the bottom (README.md); the pours grow the cavity by GAP_RADII * r.
GAP_RADII = 1.45


@dataclass(frozen=True)
class Vessel:
    """A vessel of revolution about its y axis, inner bottom at y = 0 of its own frame."""

    name: str
    bottom_radius: float  # inner radius at the bottom (m)
    top_radius: float  # inner radius at the rim (m)
    height: float  # inner height (m)
    wall: float = 0.005  # least wall and bottom thickness (m); simulated: max(this, 4 r)

    def radius_at(self, y: float) -> float:
        return self.bottom_radius + (self.top_radius - self.bottom_radius) * y / self.height

    def slope(self) -> float:
        """Outward flare of the wall: d(radius)/dy."""
        return (self.top_radius - self.bottom_radius) / self.height


CUP = Vessel("cup", 0.04, 0.04, 0.12)
BOWL = Vessel("bowl", 0.05, 0.075, 0.06)


@dataclass(frozen=True)
class Scene:
    vessel: Vessel
    volume: float  # m^3 of water at rest
    rate_deg_s: float  # tilt rate; 0 = stay upright
    max_deg: float = 130.0
    hold_s: float = 1.0  # time held at max_deg
    duration_s: float | None = None  # overrides (max/rate + hold)

    @property
    def end_time(self) -> float:
        if self.duration_s is not None:
            return self.duration_s
        return self.max_deg / self.rate_deg_s + self.hold_s


SCENES: dict[str, Scene] = {
    "cup45": Scene(CUP, 400e-6, 45.0),
    "cup120": Scene(CUP, 400e-6, 120.0),
    "bowl45": Scene(BOWL, 400e-6, 45.0),
    "gap": Scene(CUP, 400e-6, 0.0, duration_s=0.6),
}


def tilt_angle(scene: Scene, t: float) -> float:
    """Tilt (rad) at time t: constant rate from 0 to max, then held."""
    if scene.rate_deg_s <= 0.0 or t <= 0.0:
        return 0.0
    return math.radians(min(scene.rate_deg_s * t, scene.max_deg))


def tilt_rate(scene: Scene, t: float) -> float:
    if scene.rate_deg_s <= 0.0 or t < 0.0 or scene.rate_deg_s * t >= scene.max_deg:
        return 0.0
    return math.radians(scene.rate_deg_s)


def rot_z(angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def cup_pose(vessel: Vessel, theta: float) -> tuple[np.ndarray, np.ndarray]:
    """World pose (rotation matrix, origin) of the cup frame tilted by theta about its lip.

    The cup frame's origin is the inner bottom's centre of the nominal cavity; the lip is the
    rim point (top_radius, height, 0); tilting by theta turns the cup by -theta about z, so
    +x (the pouring side) goes down. Upright the origin is at (0, BASE_Y, 0).
    """
    lip_local = np.array([vessel.top_radius, vessel.height, 0.0])
    pivot = np.array([0.0, BASE_Y, 0.0]) + lip_local
    rot = rot_z(-theta)
    return rot, pivot - rot @ lip_local


def revolve_mesh(profile: list[tuple[float, float]], segments: int) -> tuple[np.ndarray, np.ndarray]:
    """A closed triangle mesh of a solid of revolution about y.

    ``profile`` is the solid's cross-section in the (r, y) half plane as a closed polygon whose
    first and last points lie on the axis (r = 0); faces come out pointing outward.
    """
    angles = np.linspace(0.0, 2.0 * math.pi, segments, endpoint=False)
    verts: list[tuple[float, float, float]] = []
    ring_index: list[int | list[int]] = []
    for r, y in profile:
        if r == 0.0:
            ring_index.append(len(verts))
            verts.append((0.0, y, 0.0))
        else:
            start = len(verts)
            verts.extend((r * math.cos(a), y, r * math.sin(a)) for a in angles)
            ring_index.append(list(range(start, start + segments)))
    faces: list[tuple[int, int, int]] = []
    for k in range(len(profile) - 1):
        a, b = ring_index[k], ring_index[k + 1]
        for j in range(segments):
            jn = (j + 1) % segments
            if isinstance(a, int) and isinstance(b, list):
                faces.append((a, b[jn], b[j]))
            elif isinstance(a, list) and isinstance(b, int):
                faces.append((a[j], a[jn], b))
            elif isinstance(a, list) and isinstance(b, list):
                faces.append((a[j], a[jn], b[jn]))
                faces.append((a[j], b[jn], b[j]))
    v = np.array(verts, dtype=np.float64)
    f = np.array(faces, dtype=np.int64)
    signed = np.einsum("ij,ij->i", v[f[:, 0]], np.cross(v[f[:, 1]], v[f[:, 2]])).sum() / 6.0
    if signed < 0.0:
        f = f[:, ::-1]
    return v, f


def vessel_profile(vessel: Vessel, gap: float, wall: float) -> list[tuple[float, float]]:
    """Cross-section of the simulated vessel's solid: the nominal cavity grown by ``gap``.

    The wall is ``wall`` thick (at least one SPH support radius, so that a volume map sees a
    whole half-space behind the wall, as it assumes), the bottom too, and the rim is a 45 degree
    chamfer from the inner edge outward and down: the lip is the inner rim edge, sharp, as the
    nominal (zero-thickness) cup's rim is.
    """
    cos_a = 1.0 / math.sqrt(1.0 + vessel.slope() ** 2)
    grow = gap / cos_a  # a wall offset by gap along its normal, measured horizontally
    yb_in = -gap
    y_top = vessel.height - gap
    r_bot = vessel.radius_at(yb_in) + grow
    r_top = vessel.radius_at(y_top) + grow
    t = wall
    # the outer wall runs parallel to the inner one, t farther out
    return [
        (0.0, yb_in - t),
        (r_bot + t / cos_a, yb_in - t),
        (r_top + t / cos_a, y_top - t),
        (r_top, y_top),
        (r_bot, yb_in),
        (0.0, yb_in),
    ]


def write_obj(path: Path, verts: np.ndarray, faces: np.ndarray) -> None:
    with path.open("w") as fh:
        for x, y, z in verts:
            fh.write(f"v {x:.7f} {y:.7f} {z:.7f}\n")
        for a, b, c in faces + 1:
            fh.write(f"f {a} {b} {c}\n")


def initial_lattice(vessel: Vessel, count: int, spacing: float, gap: float, clearance: float = 1.0) -> np.ndarray:
    """``count`` points on a cubic lattice in the simulated cavity, filled from the bottom up.

    Every point keeps ``clearance`` spacings off the simulated cavity's walls and bottom (the
    nominal cavity grown by ``gap``): a volume map pushes hard on water nearer than about a
    particle diameter, so water placed closer would blow up in the first steps. The top layer takes only as many points (from
    the middle outward) as are left. The water then settles (``--settle``) before the tilt.
    """
    pts: list[np.ndarray] = []
    left = count
    j = 0
    n_half = int((vessel.top_radius + gap) / spacing) + 2
    grid = np.arange(-n_half, n_half + 1) * spacing
    gx, gz = np.meshgrid(grid, grid, indexing="ij")
    gx, gz = gx.ravel(), gz.ravel()
    rr = np.hypot(gx, gz)
    order = np.argsort(rr, kind="stable")
    grow = gap * math.sqrt(1.0 + vessel.slope() ** 2)
    while left > 0:
        y = -gap + (j + clearance) * spacing
        if y + 0.5 * spacing > vessel.height - gap:
            raise ValueError("the water does not fit in the vessel")
        r_cell = vessel.radius_at(max(y - 0.5 * spacing, 0.0)) + grow - clearance * spacing
        inside = order[rr[order] <= r_cell]
        take = inside[: min(left, inside.size)]
        pts.append(np.stack([gx[take], np.full(take.size, y), gz[take]], axis=1))
        left -= take.size
        j += 1
    return np.concatenate(pts, axis=0)


def scene_json(
    radius: float, mesh_file: str, map_resolution: list[int], block: tuple[list[float], list[float]],
    stop_at: float, cfl_factor: float, viscosity: float,
) -> dict[str, Any]:
    return {
        "Configuration": {
            "particleRadius": radius,
            "numberOfStepsPerRenderUpdate": 1,
            "simulationMethod": 4,  # DFSPH
            "gravitation": [0.0, -G, 0.0],
            "cflMethod": 1,
            "cflFactor": cfl_factor,
            "cflMaxTimeStepSize": 0.001,
            "boundaryHandlingMethod": 2,  # Bender et al. 2019: volume maps
            "enableZSort": False,  # particle indices stay put, so crossings can be tracked
            "stopAt": stop_at,
            "enablePartioExport": False,
            "enableVTKExport": False,
            "enableRigidBodyExport": False,
            "enableStateExport": False,
            "DFSPH": {
                "minIterations": 2,
                "maxIterations": 100,
                "maxError": 0.05,
                "maxIterationsV": 100,
                "maxErrorV": 0.1,
                "enableDivergenceSolver": True,
            },
        },
        "Materials": [
            {
                "id": "Fluid",
                "density0": 1000.0,
                "viscosityMethod": 1,  # standard (explicit) viscosity
                "Standard viscosity": {"viscosity": viscosity, "viscosityBoundary": 0.0},
            }
        ],
        "RigidBodies": [
            {
                "geometryFile": mesh_file,
                "translation": [0.0, BASE_Y, 0.0],
                "rotationAxis": [0.0, 0.0, 1.0],
                "rotationAngle": 0.0,
                "scale": [1.0, 1.0, 1.0],
                "isDynamic": False,
                "isWall": False,
                "isAnimated": True,
                "mapInvert": False,
                "mapThickness": 0.0,
                "mapResolution": map_resolution,
            }
        ],
        "FluidBlocks": [{"id": "Fluid", "denseMode": 0, "start": block[0], "end": block[1]}],
    }


def load_splishsplash() -> Any:
    """Import pysplishsplash after loading the system's libGLdispatch globally: the wheel bundles
    its own copy, which can crash on import next to the system's."""
    found = ctypes.util.find_library("GLdispatch")
    for cand in ("/lib/x86_64-linux-gnu/libGLdispatch.so.0", "/usr/lib/x86_64-linux-gnu/libGLdispatch.so.0", found):
        if cand is None or (cand.startswith("/") and not os.path.exists(cand)):
            continue
        try:
            ctypes.CDLL(cand, ctypes.RTLD_GLOBAL)
            break
        except OSError:
            continue
    import pysplishsplash as sph  # noqa: PLC0415

    return sph


@dataclass
class Recorder:
    times: list[float] = field(default_factory=list)
    angles: list[float] = field(default_factory=list)
    held: list[int] = field(default_factory=list)
    cross_t: list[float] = field(default_factory=list)
    cross_x: list[float] = field(default_factory=list)
    cross_z: list[float] = field(default_factory=list)


def smoothed_outflow(t: np.ndarray, v: np.ndarray, at: np.ndarray, window: float) -> np.ndarray:
    """-dV/dt at ``at`` as (V(t - w/2) - V(t + w/2)) / w, V linearly interpolated."""
    lo = np.interp(at - window / 2, t, v)
    hi = np.interp(at + window / 2, t, v)
    return (lo - hi) / window


def summarise(scene: Scene, rec: Recorder, vp: float, args: argparse.Namespace, meta: dict[str, Any]) -> dict[str, Any]:
    keep = np.array(rec.times) >= 0.0  # the settling before the tilt is left out
    t = np.array(rec.times)[keep]
    ang = np.array(rec.angles)[keep]
    held = np.array(rec.held, dtype=np.float64)[keep] * vp
    samples = np.arange(0.0, t[-1] + 1e-9, args.sample)
    held_s = np.interp(samples, t, held)
    ang_s = np.interp(samples, t, ang)
    fine = np.arange(args.window / 2, t[-1] - args.window / 2, 0.001)
    out_fine = smoothed_outflow(t, held, fine, args.window)
    out_s = smoothed_outflow(t, held, np.clip(samples, args.window / 2, t[-1] - args.window / 2), args.window)
    peak_i = int(np.argmax(out_fine)) if out_fine.size else 0
    summary: dict[str, Any] = dict(meta)
    at_angle: dict[str, float | None] = {}
    for deg in (45, 60, 75, 90, 105, 120, 130):
        if scene.rate_deg_s > 0 and np.max(ang) >= deg - 1e-9:
            t_deg = deg / scene.rate_deg_s
            at_angle[str(deg)] = float(np.interp(t_deg, t, held) * 1e6)
        else:
            at_angle[str(deg)] = None
    summary["held_mL_at_deg"] = at_angle
    summary["held_mL_start"] = float(held[0] * 1e6)
    summary["held_mL_end"] = float(held[-1] * 1e6)
    summary["peak_outflow_mL_s"] = float(out_fine[peak_i] * 1e6) if out_fine.size else 0.0
    summary["peak_outflow_time_s"] = float(fine[peak_i]) if out_fine.size else 0.0
    summary["peak_outflow_deg"] = float(np.degrees(tilt_angle(scene, float(fine[peak_i])))) if out_fine.size else 0.0
    # onset: first time 1 % of the water has left
    gone = held[0] - held
    first = np.nonzero(gone > 0.01 * held[0])[0]
    summary["onset_deg"] = float(ang[first[0]]) if first.size else None
    ct, cx, cz = np.array(rec.cross_t), np.array(rec.cross_x), np.array(rec.cross_z)
    if ct.size:
        summary["landing_mean_x_m"] = float(cx.mean())
        summary["landing_mean_z_m"] = float(cz.mean())
        summary["landed_mL"] = float(ct.size * vp * 1e6)
        edges = np.arange(0.0, t[-1] + args.bin, args.bin)
        idx = np.digitize(ct, edges) - 1
        bins = []
        for b in range(edges.size - 1):
            sel = idx == b
            if sel.any():
                bins.append([round(float(edges[b]), 4), round(float(sel.sum() * vp * 1e6), 3),
                             round(float(cx[sel].mean()), 5), round(float(cz[sel].mean()), 5)])
        summary["landing_bins"] = {"columns": ["t_start_s", "volume_mL", "mean_x_m", "mean_z_m"],
                                   "bin_s": args.bin, "rows": bins}
    else:
        summary["landing_mean_x_m"] = None
        summary["landing_mean_z_m"] = None
        summary["landed_mL"] = 0.0
    summary["series"] = {
        "columns": ["t_s", "tilt_deg", "held_mL", "outflow_mL_s"],
        "sample_s": args.sample,
        "outflow_window_s": args.window,
        "rows": [[round(float(a), 4), round(float(b), 3), round(float(c * 1e6), 3), round(float(d * 1e6), 2)]
                 for a, b, c, d in zip(samples, ang_s, held_s, out_s)],
    }
    return summary


def run(args: argparse.Namespace) -> dict[str, Any]:
    scene = SCENES[args.scene]
    if args.end is not None:
        scene = Scene(scene.vessel, scene.volume, scene.rate_deg_s, scene.max_deg, scene.hold_s, args.end)
    vessel = scene.vessel
    radius = args.radius
    measuring_gap = scene.rate_deg_s <= 0.0
    gap = args.gap if args.gap is not None else GAP_RADII * radius
    work = Path(args.work).resolve() / f"{vessel.name}_r{radius * 1e4:.0f}_g{gap * 1e6:.0f}"
    work.mkdir(parents=True, exist_ok=True)

    wall = max(vessel.wall, 4.0 * radius)
    verts, faces = revolve_mesh(vessel_profile(vessel, gap, wall), args.segments)
    write_obj(work / "vessel.obj", verts, faces)

    # SPlisHSPlasH's particle volume is (2r)^3 (checked against the model below), so water at
    # rest packs a cubic lattice of spacing 2r.
    vp = (2.0 * radius) ** 3
    count = int(round(scene.volume / vp))
    spacing = vp ** (1.0 / 3.0)
    lattice = initial_lattice(vessel, count, spacing, gap)
    n_side = int(math.ceil((count * 1.02) ** (1.0 / 3.0))) + 1
    side = n_side * 2.0 * radius
    block = ([5.0, 5.0, 5.0], [5.0 + side, 5.0 + side, 5.0 + side])

    span = max(verts[:, 0].max() - verts[:, 0].min(), verts[:, 2].max() - verts[:, 2].min())
    height = verts[:, 1].max() - verts[:, 1].min()
    # SPlisHSPlasH grows the map's domain by 8 support radii (8 * 4r) on every side; its cells
    # must resolve the wall's distance field: 1.5 r (at most 4 mm) unless --map-cell says.
    cell = args.map_cell if args.map_cell else min(1.5 * radius, 0.004)
    grow_map = 2 * 8 * 4 * radius
    map_res = [int(math.ceil((span + grow_map) / cell)), int(math.ceil((height + grow_map) / cell)),
               int(math.ceil((span + grow_map) / cell))]
    settle = 0.0 if measuring_gap else args.settle
    stop_at = settle + scene.end_time
    cfg = scene_json(radius, "vessel.obj", map_res, block, stop_at, args.cfl, args.viscosity)
    (work / "scene.json").write_text(json.dumps(cfg, indent=1))

    os.environ.setdefault("OMP_NUM_THREADS", str(args.threads))
    sph = load_splishsplash()
    base = sph.Exec.SimulatorBase()
    base.init(sceneFile=str(work / "scene.json"), useGui=False, outputDir=str(work / "output"),
              initialPause=False, stopAt=stop_at)
    t_init = time.perf_counter()
    base.initSimulation()
    sim = sph.Simulation.getCurrent()
    fluid = sim.getFluidModel(0)
    n_total = fluid.numActiveParticles()
    if n_total < count:
        raise RuntimeError(f"fluid block made {n_total} particles, {count} needed")
    vp_sim = float(fluid.getVolume(0))
    if abs(vp_sim - vp) > 1e-4 * vp:
        raise RuntimeError(f"SPlisHSPlasH's particle volume is {vp_sim:.4e}, not {vp:.4e}")

    rot0, org0 = cup_pose(vessel, 0.0)
    world_pts = lattice @ rot0.T + org0
    inactive = sph.ParticleState.AnimatedByEmitter
    parked = 0

    def park(i: int) -> None:
        nonlocal parked
        k = parked
        parked += 1
        fluid.setPosition(i, [100.0 + 0.05 * (k % 200), -100.0, 100.0 + 0.05 * (k // 200)])
        fluid.setVelocity(i, [0.0, 0.0, 0.0])
        fluid.setParticleState(i, inactive)

    for i in range(count):
        fluid.setPosition(i, world_pts[i].tolist())
        fluid.setVelocity(i, [0.0, 0.0, 0.0])
    for i in range(count, n_total):
        park(i)
    # The boundary models (and their volume maps) are made inside runSimulation(): the body is
    # looked up in the first step's callback. The scene file puts it at its pose at t = 0.
    bodies: list[Any] = []

    def set_body(t: float) -> tuple[np.ndarray, np.ndarray]:
        if not bodies:
            bodies.append(sim.getBoundaryModel(0).getRigidBodyObject())
        body = bodies[0]
        theta = tilt_angle(scene, t)
        rot, org = cup_pose(vessel, theta)
        omega = np.array([0.0, 0.0, -tilt_rate(scene, t)])
        lip_local = np.array([vessel.top_radius, vessel.height, 0.0])
        pivot = np.array([0.0, BASE_Y, 0.0]) + lip_local
        vel = np.cross(omega, org - pivot)
        q = [0.0, 0.0, math.sin(-theta / 2), math.cos(-theta / 2)]  # (x, y, z, w), Eigen's coeffs order
        body.setPosition(org.astype(np.float32))
        body.setRotation(np.array(q, dtype=np.float32))
        body.setVelocity(vel.astype(np.float32))
        body.setAngularVelocity(omega.astype(np.float32))
        body.updateMeshTransformation()
        if len(bodies) == 1:
            bodies.append(None)
            got = np.asarray(body.getWorldSpaceRotation(), dtype=np.float64).reshape(3, 3)
            if not np.allclose(got, rot, atol=1e-5):
                raise RuntimeError(f"the body's rotation reads back as {got.tolist()}, not {rot.tolist()}")
        return rot, org

    rec = Recorder()
    active = np.zeros(n_total, dtype=bool)
    active[:count] = True
    pos_buf = np.asarray(fluid.getFieldBuffer("position")) if hasattr(fluid, "getFieldBuffer") else None

    def positions() -> np.ndarray:
        if pos_buf is not None:
            return np.array(pos_buf, dtype=np.float64).reshape(-1, 3)[:n_total]
        return np.array([fluid.getPosition(i) for i in range(n_total)], dtype=np.float64)

    prev = positions()
    wall0 = time.perf_counter()
    last_print = [wall0]
    steps = [0]
    first_step = [0.0]

    def measure(t: float, rot: np.ndarray, org: np.ndarray, x: np.ndarray) -> None:
        local = (x - org) @ rot  # rows: R^T (x - org)
        rr = np.hypot(local[:, 0], local[:, 2])
        yl = local[:, 1]
        # inside the simulated cavity (radius grown by the gap; a flared wall's radius at y)
        r_at = vessel.bottom_radius + vessel.slope() * np.clip(yl, 0.0, vessel.height)
        grow = gap * math.sqrt(1.0 + vessel.slope() ** 2)
        inside = active & (rr <= r_at + grow) & (yl > -gap - wall) & (yl < vessel.height)
        rec.times.append(t)
        rec.angles.append(math.degrees(tilt_angle(scene, t)))
        rec.held.append(int(inside.sum()))

    if settle == 0.0:
        measure(0.0, rot0, org0, prev)

    def callback() -> None:
        nonlocal prev
        tm = sph.TimeManager.getCurrent()
        t = float(tm.getTime()) - settle  # the pour's clock: the tilt starts at t = 0
        steps[0] += 1
        if steps[0] == 1:
            first_step[0] = time.perf_counter()
        x = positions()
        crossed = np.nonzero(active & (x[:, 1] < FLOOR_Y) & (prev[:, 1] >= FLOOR_Y))[0]
        below = np.nonzero(active & (x[:, 1] < FLOOR_Y))[0]
        dt = float(tm.getTimeStepSize())
        for i in crossed:
            y0, y1 = prev[i, 1], x[i, 1]
            f = (y0 - FLOOR_Y) / (y0 - y1) if y0 != y1 else 1.0
            p = prev[i] + f * (x[i] - prev[i])
            rec.cross_t.append(t - dt + f * dt)
            rec.cross_x.append(float(p[0]))
            rec.cross_z.append(float(p[2]))
        for i in below:
            park(int(i))
            active[i] = False
        rot, org = set_body(t)
        measure(t, rot, org, x)
        prev = x
        now = time.perf_counter()
        if now - last_print[0] > args.progress:
            last_print[0] = now
            held_ml = rec.held[-1] * vp * 1e6
            print(f"[{args.scene} r={radius * 1e3:.2f} mm] t={t:.3f}/{scene.end_time:.2f} s "
                  f"tilt={rec.angles[-1]:.1f} deg held={held_ml:.1f} mL landed={len(rec.cross_t) * vp * 1e6:.1f} mL "
                  f"dt={dt * 1e3:.3f} ms steps={steps[0]} wall={now - wall0:.0f} s", flush=True)

    base.setTimeStepCB(callback)
    t_sim0 = time.perf_counter()
    base.runSimulation()
    done = time.perf_counter()
    wall = done - first_step[0]  # the steps (the first one's callback on)
    init_s = first_step[0] - t_init  # set-up: the volume map (or its cache) and the first step
    print(f"[{args.scene} r={radius * 1e3:.2f} mm] done: {steps[0]} steps, {wall:.0f} s simulating, "
          f"{init_s:.0f} s set-up (volume map)", flush=True)

    meta: dict[str, Any] = {
        "scene": args.scene,
        "vessel": {"name": vessel.name, "bottom_radius_m": vessel.bottom_radius, "top_radius_m": vessel.top_radius,
                   "height_m": vessel.height, "simulated_wall_m": wall, "rim": "45 deg chamfer outward from the inner edge"},
        "water_mL": scene.volume * 1e6,
        "tilt_rate_deg_s": scene.rate_deg_s,
        "max_tilt_deg": scene.max_deg,
        "end_time_s": scene.end_time,
        "settle_s": settle,
        "base_y_m": BASE_Y,
        "floor_y_m": FLOOR_Y,
        "particle_radius_m": radius,
        "particle_volume_m3": vp,
        "particles": count,
        "wall_gap_m": gap,
        "volume_map_resolution": map_res,
        "cfl_factor": args.cfl,
        "viscosity_m2_s": args.viscosity,
        "steps": steps[0],
        "wall_s": round(wall, 1),
        "setup_s": round(init_s, 1),
        "pysplishsplash": _version(),
    }
    if measuring_gap:
        meta["gap"] = measure_gap(vessel, positions()[active], rot0, org0, vp, radius)
        print(json.dumps(meta["gap"], indent=1))
    summary = summarise(scene, rec, vp, args, meta)
    base.cleanup()
    return summary


def measure_gap(vessel: Vessel, x: np.ndarray, rot: np.ndarray, org: np.ndarray, vp: float, radius: float) -> dict[str, float]:
    """How far the settled SPH water stays off the wall and the bottom of a cylinder cup.

    A slab of the bulk (between 25 % and 75 % of the water's depth) holds N particles: its
    effective radius is sqrt(N vp / (pi L)); the wall gap is the cavity's radius less that.
    The bottom gap: the particles below the slab's middle fill a cylinder of that effective
    radius up from the bottom gap.
    """
    local = (x - org) @ rot
    y = local[:, 1]
    depth = float(np.count_nonzero(y > -1.0)) * vp / (math.pi * vessel.top_radius ** 2)
    lo, hi = 0.25 * depth, 0.75 * depth
    n_slab = np.count_nonzero((y > lo) & (y < hi))
    r_eff = math.sqrt(n_slab * vp / (math.pi * (hi - lo)))
    mid = 0.5 * depth
    n_below = np.count_nonzero(y < mid)
    bottom = mid - n_below * vp / (math.pi * r_eff ** 2)
    top = float(np.percentile(y, 99.5))
    return {
        "effective_radius_m": r_eff,
        "wall_gap_m": vessel.top_radius - r_eff,
        "bottom_gap_m": bottom,
        "wall_gap_radii": (vessel.top_radius - r_eff) / radius,
        "bottom_gap_radii": bottom / radius,
        "nominal_depth_m": depth,
        "top_particle_y_m": top,
    }


def _version() -> str:
    try:
        from importlib.metadata import version  # noqa: PLC0415

        return version("pysplishsplash")
    except Exception:  # noqa: BLE001
        return "unknown"


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0], formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--scene", choices=sorted(SCENES), required=True)
    p.add_argument("--radius", type=float, default=0.002, help="particle radius (m)")
    p.add_argument("--gap", type=float, default=None, help="wall gap to correct for (m)")
    p.add_argument("--threads", type=int, default=1, help="OpenMP threads (more oversubscribe a shared 2-core machine)")
    p.add_argument("--settle", type=float, default=0.3, help="seconds upright before the tilt starts")
    p.add_argument("--end", type=float, default=None, help="end the pour at this time (s) instead")
    p.add_argument("--cfl", type=float, default=1.0, help="CFL factor")
    p.add_argument("--viscosity", type=float, default=1e-6, help="kinematic viscosity (m^2/s)")
    p.add_argument("--segments", type=int, default=96, help="sides of the vessel's mesh")
    p.add_argument("--map-cell", type=float, default=None, help="volume map cell size (m)")
    p.add_argument("--sample", type=float, default=0.04, help="time series sampling (s)")
    p.add_argument("--window", type=float, default=0.05, help="outflow smoothing window (s)")
    p.add_argument("--bin", type=float, default=0.1, help="landing point time bins (s)")
    p.add_argument("--progress", type=float, default=20.0, help="seconds between progress lines")
    p.add_argument("--work", default=str(HERE / "work"), help="scratch folder (volume map caches)")
    p.add_argument("--out", default=str(HERE / "results"))
    p.add_argument("--tag", default="", help="appended to the result's file name (e.g. _cfl05)")
    args = p.parse_args(argv)
    summary = run(args)
    out = Path(args.out)
    if args.scene == "gap" and args.gap is not None and args.gap == 0.0:
        args.scene = "gap_uncorrected"
    out.mkdir(parents=True, exist_ok=True)
    name = out / f"{args.scene}_r{args.radius * 1e4:.0f}{args.tag}.json"
    name.write_text(json.dumps(summary, separators=(",", ":")) + "\n")
    short = {k: v for k, v in summary.items() if k not in ("series", "landing_bins")}
    print(json.dumps(short, indent=1))
    print(f"wrote {name}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
