// The wasm core from node (`node --test web/test/`, after scripts/wasm): a tap into a cup,
// the ledger, a key particle's path against the ballistic one, errors as exceptions, the
// scene's meshes, and the same volumes as the native core for the same inputs.
import { test } from "node:test";
import assert from "node:assert/strict";
import { execFileSync } from "node:child_process";
import { existsSync } from "node:fs";
import { fileURLToPath } from "node:url";

import pk from "./load.js";
import { labTracked, tapIntoCup } from "./scenes.js";

const ROOT = fileURLToPath(new URL("../../", import.meta.url));

test("a tap into a cup for 2 s: the cup holds what fell in, the ledger balances", () => {
  const world = new pk.World({ model: "key_particles", join_distance: 0.02 });
  const tap = world.add_tap([0.0, 0.35, 0.0], { speed: 0.5, flow_rate: 30e-6 });
  const cup = world.add_container(pk.Cavity.cup(0.04, 0.1), { position: [0.0, 0.05, 0.0] });
  for (let i = 0; i < 120; i++) {
    world.step(1 / 60).free();
    const l = world.ledger();
    assert.ok(l.relative_imbalance() < 1e-12, `step ${i}: imbalance ${l.relative_imbalance()}`);
    l.free();
  }
  const l = world.ledger();
  assert.ok(Math.abs(world.time - 2.0) < 1e-12);
  assert.ok(Math.abs(l.emitted - 60e-6) < 1e-9, `emitted ${l.emitted}`);
  assert.ok(world.volume(cup) > 40e-6, `the cup holds ${world.volume(cup)}`);
  assert.equal(l.held, world.volume(cup));
  assert.equal(l.spilled, 0);
  world.set_tap_open(tap, false);
  assert.equal(world.model, "key_particles");
  assert.ok(Math.abs(world.join_distance - 0.02) < 1e-9);
  l.free();
  world.free();
});

test("a key particle follows p0 + v0 t + g t²/2 to 1e-5 m over 1 s", () => {
  const world = new pk.World({ ground_height: -1000 });
  const p0 = [0.2, 10.0, -0.1];
  const n = Math.hypot(1, 0.5, 0.3);
  const dir = [1 / n, 0.5 / n, 0.3 / n];
  const tap = world.add_tap(p0, { direction: dir, speed: 2.0, flow_rate: 1e-6 });
  world.step(1 / 60).free();
  world.set_tap_open(tap, false);
  const born = world.time;
  const v0 = dir.map((d) => Math.fround(Math.fround(d) * 2.0));
  let worst = 0;
  for (let i = 0; i < 60; i++) {
    world.step(1 / 60).free();
    const tau = world.time - born;
    // The first segment's head (the emitted stretch broke in two once unfed, as it does in
    // the core's own test of this path, rust/pourkit/tests/it/trajectory.rs).
    const p = world.key_particle_positions().slice(0, 3);
    const g = [0, -9.81, 0];
    for (let k = 0; k < 3; k++) {
      const want = Math.fround(p0[k]) + v0[k] * tau + 0.5 * Math.fround(g[k]) * tau * tau;
      worst = Math.max(worst, Math.abs(p[k] - want));
    }
  }
  assert.ok(worst < 1e-5, `${worst} m off the parabola`);
  world.free();
});

test("bad input throws with the core's message and changes nothing", () => {
  const world = new pk.World();
  assert.throws(() => world.step(2), { name: "RangeError", message: "dt must lie in [0.000001, 1], got 2" });
  assert.throws(() => world.step("2cm"), { name: "TypeError", message: /dt must be a number/ });
  assert.throws(() => new pk.World({ joindistance: 0.02 }), { name: "TypeError", message: /no option "joindistance"/ });
  assert.throws(() => new pk.World({ model: "sph" }), { name: "RangeError", message: /model must be one of/ });
  assert.throws(() => world.add_tap([0, 0.35], {}), { name: "RangeError", message: /position must have 3/ });
  assert.throws(() => pk.Cavity.cup(-1, 0.1), { name: "RangeError", message: /radius/ });
  assert.throws(() => pk.Cavity.from_mesh([0, 0, 0, 1, 0, 0, 0, 1, 0], [0, 1, 2]), { name: "RangeError", message: /bad cavity mesh/ });
  const other = new pk.World();
  const cup = other.add_container(pk.Cavity.cup(0.04, 0.1), {});
  assert.throws(() => world.volume(cup), { name: "ReferenceError", message: /belongs to another world/ });
  other.remove_container(cup);
  assert.throws(() => other.volume(cup), { name: "ReferenceError", message: /unknown container/ });
  assert.equal(world.time, 0);
  world.free();
  other.free();
});

test("cavities from primitives and from vertex and face arrays", () => {
  const box = pk.Cavity.box(0.1, 0.05, 0.08);
  assert.ok(Math.abs(box.volume / (0.1 * 0.05 * 0.08) - 1) < 1e-6, `${box.volume}`);
  // The same box from arrays: corners i = x | y << 1 | z << 2, faces turned outward.
  const v = [];
  for (let i = 0; i < 8; i++) v.push(i & 1 ? 0.05 : -0.05, i & 2 ? 0.05 : 0, i & 4 ? 0.04 : -0.04);
  const f = [0, 1, 5, 0, 5, 4, 2, 6, 7, 2, 7, 3, 0, 2, 3, 0, 3, 1, 4, 5, 7, 4, 7, 6, 0, 4, 6, 0, 6, 2, 1, 3, 7, 1, 7, 5];
  const mesh = pk.Cavity.from_mesh(new Float64Array(v), new Uint32Array(f));
  assert.ok(Math.abs(mesh.volume - box.volume) < 1e-12, `${mesh.volume} vs ${box.volume}`);
  assert.ok(pk.Cavity.cone(0.02, 0.04, 0.1).volume > 0);
  assert.ok(pk.Cavity.beaker(0.045, 0.1, 0.008).volume > 0);
});

test("scene_meshes: the named meshes of the one assembly, as typed arrays", () => {
  const world = new pk.World();
  world.add_tap([0.0, 0.35, 0.0], {});
  world.add_container(pk.Cavity.cup(0.04, 0.1), { position: [0.0, 0.05, 0.0], name: "cup" });
  for (let i = 0; i < 30; i++) world.step(1 / 60).free();
  const meshes = world.scene_meshes();
  const names = meshes.map((m) => m.name);
  assert.deepEqual(names.slice(0, 3), ["ground", "cup glass", "cup liquid"]);
  assert.ok(names.some((n) => n.startsWith("stream ")), names.join(", "));
  for (const m of meshes) {
    const n = m.positions.length / 3;
    assert.ok(m.positions instanceof Float32Array && m.indices instanceof Uint32Array);
    assert.equal(m.normals.length, 3 * n);
    assert.equal(m.colors.length, 4 * n);
    assert.ok(m.indices.every((i) => i < n));
    assert.ok(["ground", "glass", "held_liquid", "stream", "droplets"].includes(m.role), m.role);
    m.free();
  }
  world.free();
});

function native() {
  const python = process.env.POURKIT_PYTHON ?? `${ROOT}.venv/bin/python`;
  assert.ok(existsSync(python), `no Python at ${python}: run scripts/setup (or set POURKIT_PYTHON)`);
  return JSON.parse(execFileSync(python, [`${ROOT}web/test/native.py`], { encoding: "utf8" }));
}

// Largest relative difference between two nested arrays of numbers (0 when bit-for-bit).
function worst(a, b) {
  if (Array.isArray(a)) return Math.max(0, ...a.map((x, i) => worst(x, b[i])));
  if (a === b) return 0;
  return Math.abs(a - b) / Math.max(Math.abs(a), Math.abs(b));
}

// The tap into a cup (both models, with a tipped pour) matches bit for bit. The tracked lab
// run does too but in the middle of its pour (t = 7 s), where the math functions (sin, cos,
// exp, ...) of glibc and of the wasm std's libm differ in the last bit: within 1e-5 relative
// there (1.7e-6 measured), and bit for bit again once the pour is over.
const TOLERANCE = { "tap_into_cup key_particles": 0, "tap_into_cup dense_particles": 0, lab_tracked: 1e-5 };

test("the same volumes as the native core for the same inputs", () => {
  const want = native();
  const got = {
    "tap_into_cup key_particles": tapIntoCup(pk, "key_particles"),
    "tap_into_cup dense_particles": tapIntoCup(pk, "dense_particles"),
    lab_tracked: labTracked(pk),
  };
  for (const [name, scene] of Object.entries(want)) {
    const mine = got[name];
    const w = Math.max(worst(mine.volumes, scene.volumes), worst(mine.ledger, scene.ledger));
    const p = worst(mine.key_particles, scene.key_particles);
    console.log(`${name}: volumes and ledger ${w === 0 ? "bit for bit" : `within ${w.toExponential(2)} relative`}, key particles ${p === 0 ? "bit for bit" : `within ${p.toExponential(2)}`}`);
    assert.ok(w <= TOLERANCE[name], `${name}: volumes differ by ${w} relative`);
    assert.ok(p <= TOLERANCE[name], `${name}: key particles differ by ${p} relative`);
  }
});
