// The scenes of native.py, built with the wasm core call for call: what the node test
// compares with the native figures.
import { readFileSync } from "node:fs";
import { parseTrackCsv } from "../lab.js";

const DATA = new URL("../../python/pourkit/data/", import.meta.url);

function readout(world) {
  const l = world.ledger();
  const out = {
    ledger: [l.initial, l.emitted, l.held, l.falling, l.spilled],
    key_particles: Array.from(world.key_particle_positions().slice(0, 6)),
  };
  l.free();
  return out;
}

export function tapIntoCup(pk, model) {
  const world = new pk.World({ model });
  world.add_tap([0.0, 0.35, 0.0], { speed: 0.5, flow_rate: 30e-6 });
  const cup = world.add_container(pk.Cavity.cup(0.04, 0.1), { position: [0.0, 0.05, 0.0] });
  const volumes = [];
  for (let i = 0; i < 180; i++) {
    if (i === 120) world.set_pose(cup, [0.0, 0.05, 0.0], [0.0, 0.0, -0.5, 0.8660254037844386]);
    world.step(1 / 60).free();
    if (i % 30 === 29) volumes.push(world.volume(cup));
  }
  const out = { volumes, ...readout(world) };
  world.free();
  return out;
}

export function labTracked(pk) {
  const world = new pk.World();
  world.add_tap([0.0, 0.35, 0.0], { speed: 0.3, flow_rate: 30e-6 });
  const cup = world.add_container(pk.Cavity.cup(0.035, 0.09), { position: [0.0, 0.15, 0.0], name: "cup", filter: true });
  const beaker = world.add_container(pk.Cavity.beaker(0.045, 0.1, 0.008), {
    position: [0.36, 0.0, 0.0],
    name: "beaker",
    color: [0.9, 0.5, 0.3, 0.5],
    filter: true,
  });
  world.feed_track(cup, parseTrackCsv(readFileSync(new URL("lab_cup.csv", DATA), "utf8")));
  world.feed_track(beaker, parseTrackCsv(readFileSync(new URL("lab_beaker.csv", DATA), "utf8")));
  const volumes = [];
  for (let i = 0; i < 600; i++) {
    world.step(1 / 60).free();
    if (i % 60 === 59) volumes.push([world.volume(cup), world.volume(beaker)]);
  }
  const out = { volumes, ...readout(world) };
  world.free();
  return out;
}
