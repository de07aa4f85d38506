// The page: the seed's experiment in the browser. A tap runs forever; drag the cup under the
// stream with the mouse or a finger (pointer events), tilt it with the wheel, the arrow keys
// (or Q/E) or a second finger, and pour into the beaker. Both models are switchable; a
// recorded track (CSV: t,x,y,z,qx,qy,qz,qw) can be loaded and played on the cup.

import init, * as pk from "./pkg/pourkit_wasm.js";
import { labWorld, parseTrackCsv, benchLab } from "./lab.js";
import { Renderer } from "./render.js";

const $ = (id) => document.getElementById(id);
const ML = 1e-6;
const MAX_TILT = (140 * Math.PI) / 180;

const hand = { position: [0.12, 0.1, 0.0], tilt: 0 }; // where the pointer holds the cup
let scene = null; // { world, tap, cup, beaker }
let model = "key_particles";
let track = null; // { end } while a loaded track plays on the cup
let renderer = null;
let last = null;
let paused = false; // while the step benchmark runs: no frames, so no drawing beside it
const times = { step: 0, meshes: 0, draw: 0, frame: 0 };

function rotation(tilt) {
  // About -z: the cup's +x side goes down (toward the beaker), as the lab's tracks tip it.
  return [0, 0, -Math.sin(tilt / 2), Math.cos(tilt / 2)];
}

function build() {
  if (scene) scene.world.free();
  scene = labWorld(pk, { model, cupPosition: hand.position });
  scene.world.set_pose(scene.cup, hand.position, rotation(hand.tilt));
  track = null;
  $("model").value = model;
}

function show(id, value, text) {
  const el = $(id);
  el.dataset.value = String(value);
  el.textContent = text;
}

function panel(stats) {
  const w = scene.world;
  const cup = w.volume(scene.cup), beaker = w.volume(scene.beaker);
  const l = w.ledger();
  show("cup-volume", cup, `${(cup / ML).toFixed(1)} mL`);
  show("beaker-volume", beaker, `${(beaker / ML).toFixed(1)} mL`);
  show("emitted", l.emitted, `${(l.emitted / ML).toFixed(1)} mL`);
  show("held", l.held, `${(l.held / ML).toFixed(1)} mL`);
  show("falling", l.falling, `${(l.falling / ML).toFixed(1)} mL`);
  show("spilled", l.spilled, `${(l.spilled / ML).toFixed(1)} mL`);
  show("imbalance", l.relative_imbalance(), l.relative_imbalance().toExponential(1));
  const flying = model === "dense_particles" ? `${stats.dense_particles} dense` : `${stats.key_particles} key`;
  show("particles", stats.key_particles + stats.dense_particles, `${flying}, ${stats.droplets} drops`);
  show("time", w.time, `${w.time.toFixed(2)} s`);
  show("step-ms", times.step, `${times.step.toFixed(2)} ms`);
  show("meshes-ms", times.meshes, `${times.meshes.toFixed(2)} ms`);
  show("draw-ms", times.draw, `${times.draw.toFixed(2)} ms`);
  show("frame-ms", times.frame, `${times.frame.toFixed(1)} ms`);
  l.free();
}

// An exponential average, so the panel's times are readable.
function smooth(key, value) {
  times[key] = times[key] === 0 ? value : 0.9 * times[key] + 0.1 * value;
}

function frame(now) {
  if (paused) return;
  const dt = last === null ? 1 / 60 : Math.min(Math.max((now - last) / 1000, 1 / 240), 1 / 20);
  if (last !== null) smooth("frame", now - last);
  last = now;
  const w = scene.world;
  if (track && w.time > track.end) {
    const p = w.pose(scene.cup);
    hand.position = [p[0], p[1], p[2]];
    hand.tilt = -2 * Math.atan2(p[5], p[6]);
    track = null;
    $("play").textContent = "play track";
  }
  if (!track) w.set_pose(scene.cup, hand.position, rotation(hand.tilt));
  const t0 = performance.now();
  const stats = w.step(dt);
  const t1 = performance.now();
  const meshes = w.scene_meshes().map((m) => {
    const plain = { name: m.name, role: m.role, positions: m.positions, normals: m.normals, colors: m.colors, indices: m.indices };
    m.free();
    return plain;
  });
  const t2 = performance.now();
  renderer.draw(meshes);
  renderer.sync();
  const t3 = performance.now();
  smooth("step", t1 - t0);
  smooth("meshes", t2 - t1);
  smooth("draw", t3 - t2);
  panel(stats);
  stats.free();
  requestAnimationFrame(frame);
}

function resize() {
  const canvas = $("view");
  // At most 1.5 pixels per CSS pixel: sharp enough on a phone, and half the fragments of
  // its native 2.75 where WebGL runs in software.
  const ratio = Math.min(window.devicePixelRatio || 1, 1.5);
  canvas.width = Math.round(canvas.clientWidth * ratio);
  canvas.height = Math.round(canvas.clientHeight * ratio);
}

// Pointer input: the first pointer drags the cup in the plane z = 0; a second one (a finger)
// tilts it by the turn of the line between the two.
function pointers(canvas) {
  const down = new Map();
  let grab = null, twist = null;
  const at = (e) => {
    const r = canvas.getBoundingClientRect();
    return [e.clientX - r.left, e.clientY - r.top];
  };
  const angle = () => {
    const [a, b] = [...down.values()];
    return Math.atan2(b[1] - a[1], b[0] - a[0]);
  };
  canvas.addEventListener("pointerdown", (e) => {
    canvas.setPointerCapture(e.pointerId);
    down.set(e.pointerId, at(e));
    if (down.size === 1) {
      const [x, y] = at(e);
      const p = renderer.unproject(x, y, 0);
      grab = { id: e.pointerId, offset: [hand.position[0] - p[0], hand.position[1] - p[1]] };
    } else if (down.size === 2) {
      twist = { angle: angle(), tilt: hand.tilt };
    }
    e.preventDefault();
  });
  canvas.addEventListener("pointermove", (e) => {
    if (!down.has(e.pointerId)) return;
    down.set(e.pointerId, at(e));
    if (twist && down.size >= 2) {
      const turn = angle() - twist.angle; // unwrapped to (-π, π]
      hand.tilt = clampTilt(twist.tilt + Math.atan2(Math.sin(turn), Math.cos(turn)));
    } else if (grab && grab.id === e.pointerId) {
      const [x, y] = at(e);
      const p = renderer.unproject(x, y, 0);
      hand.position = [p[0] + grab.offset[0], Math.max(0, Math.min(0.6, p[1] + grab.offset[1])), 0];
    }
    e.preventDefault();
  });
  const up = (e) => {
    down.delete(e.pointerId);
    if (down.size < 2) twist = null;
    if (grab && grab.id === e.pointerId) grab = null;
  };
  canvas.addEventListener("pointerup", up);
  canvas.addEventListener("pointercancel", up);
  canvas.addEventListener("wheel", (e) => {
    hand.tilt = clampTilt(hand.tilt + e.deltaY * 0.003);
    e.preventDefault();
  }, { passive: false });
  window.addEventListener("keydown", (e) => {
    const step = (5 * Math.PI) / 180;
    if (e.key === "ArrowRight" || e.key === "e") hand.tilt = clampTilt(hand.tilt + step);
    else if (e.key === "ArrowLeft" || e.key === "q") hand.tilt = clampTilt(hand.tilt - step);
    else if (e.key === "r") hand.tilt = 0;
  });
}

function clampTilt(t) {
  return Math.max(-MAX_TILT, Math.min(MAX_TILT, t));
}

// Plays a track on the cup from now: its times are moved to start 50 ms ahead of the world.
function play(text) {
  const rows = parseTrackCsv(text);
  const shift = scene.world.time + 0.05 - rows[0];
  for (let i = 0; i < rows.length; i += 8) rows[i] += shift;
  scene.world.feed_track(scene.cup, rows);
  track = { end: rows[rows.length - 8] };
  $("play").textContent = "playing…";
}

async function main() {
  try {
    await init();
  } catch (error) {
    $("error").textContent = `The wasm isn't built (${error.message}): run scripts/wasm, then reload.`;
    throw error;
  }
  renderer = new Renderer($("view"));
  resize();
  window.addEventListener("resize", resize);
  pointers($("view"));
  $("model").addEventListener("change", (e) => {
    model = e.target.value;
    build();
  });
  $("track").addEventListener("change", async (e) => {
    const file = e.target.files[0];
    if (file) play(await file.text());
  });
  $("play").addEventListener("click", async () => {
    const response = await fetch("data/lab_cup.csv");
    play(await response.text());
  });
  build();
  // For tests and the console: the world, the handles, and where a world point is drawn.
  window.pourkit = {
    get scene() { return scene; },
    hand,
    project: (p) => renderer.project(p),
    setModel: (m) => { model = m; build(); },
    play,
    // The lab scene's step benchmark (web/lab.js), with the page's frames stopped (and a
    // second for the software GL to finish) so that nothing draws beside it.
    bench: async (steps = 600) => {
      const get = async (name) => parseTrackCsv(await (await fetch(`data/${name}.csv`)).text());
      const tracks = { cup: await get("lab_cup"), beaker: await get("lab_beaker") };
      paused = true;
      await new Promise((resolve) => setTimeout(resolve, 1000));
      const result = benchLab(pk, tracks, { steps });
      paused = false;
      last = null;
      requestAnimationFrame(frame);
      return result;
    },
    times,
    ready: true,
  };
  requestAnimationFrame(frame);
}

main();
