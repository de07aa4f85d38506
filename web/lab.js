// The lab scene of the seed's experiment (python/pourkit/data/lab.toml, which python's lab_scene
// builds; tests/test_scene_file.py checks these constants against it), for the page,
// the node tests and the step benchmark: a tap that runs forever, a cup and a beaker, and, for
// the benchmark, the recorded hand tracks (python/pourkit/data/lab_*.csv).

export const TAP_POSITION = [0.0, 0.35, 0.0];
export const TAP_SPEED = 0.3;
export const TAP_FLOW_RATE = 30e-6;
export const CUP = { radius: 0.035, height: 0.09 };
export const BEAKER = { radius: 0.045, height: 0.1, spout_depth: 0.008, position: [0.36, 0.0, 0.0] };

// A track CSV (a header naming t,x,y,z,qx,qy,qz,qw in any order; extra columns ignored) as
// flat rows of 8, what World.feed_track takes.
export function parseTrackCsv(text) {
  const lines = text.replace(/^\uFEFF/, "").split(/\r?\n/).filter((l) => l.trim() !== "");
  if (lines.length === 0) throw new Error("the track file is empty");
  const header = lines[0].split(",").map((h) => h.trim());
  const columns = ["t", "x", "y", "z", "qx", "qy", "qz", "qw"].map((name) => {
    const i = header.indexOf(name);
    if (i < 0) throw new Error(`the track has no column ${name} (its header: ${lines[0]})`);
    return i;
  });
  const rows = new Float64Array(8 * (lines.length - 1));
  lines.slice(1).forEach((line, r) => {
    const cells = line.split(",");
    columns.forEach((c, k) => {
      const value = Number(cells[c]);
      if (cells[c] === undefined || cells[c].trim() === "" || Number.isNaN(value)) {
        throw new Error(`line ${r + 2} of the track: ${JSON.stringify(cells[c])} is not a number`);
      }
      rows[8 * r + k] = value;
    });
  });
  return rows;
}

// The lab world: tap, cup (at `cupPosition`) and beaker; with `tracks`, both hands' recorded
// tracks fed through a One Euro filter, as python's lab_scene does.
export function labWorld(pk, { model = "key_particles", cupPosition = [0.0, 0.15, 0.0], tracks = null } = {}) {
  const world = new pk.World({ model });
  const tap = world.add_tap(TAP_POSITION, { speed: TAP_SPEED, flow_rate: TAP_FLOW_RATE });
  const filter = tracks ? { filter: true } : {};
  const cup = world.add_container(pk.Cavity.cup(CUP.radius, CUP.height), {
    position: cupPosition,
    name: "cup",
    ...filter,
  });
  const beaker = world.add_container(pk.Cavity.beaker(BEAKER.radius, BEAKER.height, BEAKER.spout_depth), {
    position: BEAKER.position,
    name: "beaker",
    color: [0.9, 0.5, 0.3, 0.5],
    ...filter,
  });
  if (tracks) {
    world.feed_track(cup, tracks.cup);
    world.feed_track(beaker, tracks.beaker);
  }
  return { world, tap, cup, beaker };
}

// Steps the tracked lab scene `steps` times at 60 Hz, `repeat` times over; the best mean step
// time, µs, with what the cup and beaker hold at the end (the figures the README compares
// with native: rust/pourkit-wasm/examples/lab_bench.rs runs the same).
export function benchLab(pk, tracks, { model = "key_particles", steps = 600, repeat = 5, now = () => performance.now() } = {}) {
  let best = Infinity, cup = 0, beaker = 0;
  for (let r = 0; r < repeat; r++) {
    const lab = labWorld(pk, { model, tracks });
    const t0 = now();
    for (let i = 0; i < steps; i++) lab.world.step(1 / 60).free();
    best = Math.min(best, (1000 * (now() - t0)) / steps);
    cup = lab.world.volume(lab.cup);
    beaker = lab.world.volume(lab.beaker);
    lab.world.free();
  }
  return { model, steps, step_us: best, cup, beaker };
}
