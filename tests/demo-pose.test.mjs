// @ts-check
// The wasm core in Node, no browser: open the demo project, play its walk, and check a
// bone's world transform against forward kinematics computed here, from the project's
// JSON source, independently of the Rust code.
import assert from "node:assert/strict";
import { readFileSync } from "node:fs";
import { test } from "node:test";
import { boneWorld, loadCoreNode, worldTransforms } from "@gelenk/core/node";

const demoFile = new URL("../public/demo/hero.gelenk", import.meta.url);
const demoSource = JSON.parse(readFileSync(new URL("../public/demo/hero/hero.json", import.meta.url), "utf8"));

/** @typedef {{ a: number, b: number, c: number, d: number, x: number, y: number }} Affine */

/**
 * Linear interpolation between the keys around `time` (held outside them).
 * @template K
 * @param {K[] & { time: number }[] | undefined} keys
 * @param {number} time
 * @param {(key: K) => number[]} read
 * @returns {number[] | undefined}
 */
function sample(keys, time, read) {
  if (!keys?.length) return undefined;
  let i = 0;
  while (i + 1 < keys.length && keys[i + 1].time <= time) i++;
  const j = Math.min(i + 1, keys.length - 1);
  if (i === j || time <= keys[i].time) return read(keys[time <= keys[0].time ? 0 : i]);
  const f = (time - keys[i].time) / (keys[j].time - keys[i].time);
  const a = read(keys[i]);
  const b = read(keys[j]);
  return a.map((v, i) => v + (b[i] - v) * f);
}

/** @typedef {{ name: string, parent?: string, x?: number, y?: number, rotation?: number, scaleX?: number, scaleY?: number }} SourceBone */
/** @typedef {{ time: number, value: number }} ValueKey */
/** @typedef {{ time: number, x: number, y: number }} VectorKey */
/** @typedef {{ rotate?: ValueKey[], translate?: VectorKey[], scale?: VectorKey[] }} BoneKeys */

/**
 * World transform of `name` at `time` in the walk, by matrix products up the parent chain.
 * @param {string} name
 * @param {number} time
 * @returns {Affine}
 */
function expectedWorld(name, time) {
  /** @type {SourceBone} */
  const bone = demoSource.bones.find((/** @type {SourceBone} */ b) => b.name === name);
  /** @type {BoneKeys} */
  const keys = demoSource.animations[0].bones[name] ?? {};
  const t = time % demoSource.animations[0].duration;
  const [dr] = sample(keys.rotate, t, (/** @type {ValueKey} */ k) => [k.value]) ?? [0];
  const [dx, dy] = sample(keys.translate, t, (/** @type {VectorKey} */ k) => [k.x, k.y]) ?? [0, 0];
  const [sx, sy] = sample(keys.scale, t, (/** @type {VectorKey} */ k) => [k.x, k.y]) ?? [1, 1];
  const rot = (((bone.rotation ?? 0) + dr) * Math.PI) / 180;
  const scaleX = (bone.scaleX ?? 1) * sx;
  const scaleY = (bone.scaleY ?? 1) * sy;
  /** @type {Affine} */
  const local = {
    a: Math.cos(rot) * scaleX,
    b: -Math.sin(rot) * scaleY,
    c: Math.sin(rot) * scaleX,
    d: Math.cos(rot) * scaleY,
    x: (bone.x ?? 0) + dx,
    y: (bone.y ?? 0) + dy,
  };
  if (!bone.parent) return local;
  const p = expectedWorld(bone.parent, time);
  return {
    a: p.a * local.a + p.b * local.c,
    b: p.a * local.b + p.b * local.d,
    c: p.c * local.a + p.d * local.c,
    d: p.c * local.b + p.d * local.d,
    x: p.a * local.x + p.b * local.y + p.x,
    y: p.c * local.x + p.d * local.y + p.y,
  };
}

/**
 * @param {Affine} actual
 * @param {Affine} expected
 * @param {string} what
 */
function assertClose(actual, expected, what) {
  for (const k of /** @type {const} */ (["a", "b", "c", "d", "x", "y"])) {
    assert.ok(
      Math.abs(actual[k] - expected[k]) < 1e-3,
      `${what}.${k}: core says ${actual[k]}, independent FK says ${expected[k]}`,
    );
  }
}

test("the demo's hand follows the walk at two times, as forward kinematics predicts", () => {
  const core = loadCoreNode();
  const project = core.wasm.Project.load(readFileSync(demoFile));
  const character = new core.wasm.Character(project);
  character.setAnimation("walk", true);
  const seen = [];
  for (const time of [0.2, 0.65]) {
    character.setTime(time);
    character.update();
    const hand = boneWorld(core, project, character, "hand_left");
    assert.ok(hand, "the demo has a bone named hand_left");
    assertClose(hand, expectedWorld("hand_left", time), `hand_left at ${time}s`);
    seen.push(hand.x);
  }
  assert.notEqual(seen[0], seen[1], "the hand moves between the two times");
});

test("world transforms are read straight from wasm memory, 6 floats per bone", () => {
  const core = loadCoreNode();
  const project = core.wasm.Project.load(readFileSync(demoFile));
  const character = new core.wasm.Character(project);
  const view = worldTransforms(core, character);
  assert.equal(view.length, project.boneNames().length * 6);
  const torso = project.boneNames().indexOf("torso");
  // The torso points straight up in the setup pose: a = cos 90° = 0, c = sin 90° = 1.
  assert.ok(Math.abs(view[torso * 6]) < 1e-6);
  assert.ok(Math.abs(view[torso * 6 + 2] - 1) < 1e-6);
});

test("a damaged file is refused with a message that names the problem", () => {
  const core = loadCoreNode();
  const bytes = readFileSync(demoFile);
  assert.throws(() => core.wasm.Project.load(bytes.subarray(0, bytes.length - 10)), /truncated/);
  assert.throws(() => core.wasm.Project.load(new TextEncoder().encode("hello")), /not a \.gelenk file/);
  const character = new core.wasm.Character(core.wasm.Project.load(bytes));
  assert.throws(() => character.setAnimation("moonwalk", true), /no animation or blend space named 'moonwalk'/);
});
