// @ts-check
// The same scenarios through the wasm API in Node and through the native CLI
// (`gelenk simulate`) give the same numbers: one runtime, two compilations.
import assert from "node:assert/strict";
import { spawnSync } from "node:child_process";
import { readdirSync, readFileSync } from "node:fs";
import { test } from "node:test";
import { fileURLToPath } from "node:url";
import { loadCoreNode, worldTransforms } from "@gelenk/core/node";

const root = fileURLToPath(new URL("..", import.meta.url));
const demo = `${root}public/demo/hero.gelenk`;
const scenarioDir = `${root}tests/scenarios/`;

/** @typedef {{ op: string, [key: string]: any }} Step */
/** @typedef {{ samples: { bones: number[][] }[], events: Record<string, unknown>[] }} Result */

/**
 * @param {string} scenarioPath
 * @returns {Result}
 */
function native(scenarioPath) {
  const run = spawnSync(
    "cargo",
    [
      "run",
      "--quiet",
      "--manifest-path",
      `${root}core-rs/Cargo.toml`,
      "-p",
      "gelenk-cli",
      "--",
      "simulate",
      demo,
      scenarioPath,
    ],
    { encoding: "utf8", maxBuffer: 64 * 1024 * 1024 },
  );
  assert.equal(run.status, 0, run.stderr);
  return JSON.parse(run.stdout);
}

/**
 * Runs a scenario through the wasm API, step for step as `gelenk simulate` does.
 * @param {Step[]} steps
 * @returns {Result}
 */
function wasm(steps) {
  const core = loadCoreNode();
  const project = core.wasm.Project.load(readFileSync(demo));
  const character = new core.wasm.Character(project);
  /** @type {Result} */
  const result = { samples: [], events: [] };
  for (const s of steps) {
    switch (s.op) {
      case "set":
        character.setLayer(s.layer, s.name, s.loop ?? true, s.mix ?? 0, s.speed ?? 1, s.start, s.end);
        break;
      case "add":
        character.addLayer(s.layer, s.name, s.loop ?? true, s.mix ?? 0, s.delay ?? undefined);
        break;
      case "clear":
        character.clearLayer(s.layer);
        break;
      case "weight":
        character.setLayerWeight(s.layer, s.value);
        break;
      case "additive":
        character.setLayerAdditive(s.layer, s.value);
        break;
      case "mask":
        character.setLayerMask(s.layer, s.bones, s.recursive ?? false);
        break;
      case "parameter":
        character.setParameter(s.name, s.value);
        break;
      case "skin":
        character.setSkin(s.name ?? undefined);
        break;
      case "seek":
        character.setTime(s.seconds);
        break;
      case "advance":
        character.advance(s.seconds);
        if (character.eventCount() > 0) result.events.push(...character.takeEvents());
        break;
      case "sample": {
        character.update();
        const m = worldTransforms(core, character);
        const bones = [];
        for (let i = 0; i < m.length; i += 6) bones.push(Array.from(m.subarray(i, i + 6)));
        result.samples.push({ bones });
        break;
      }
      default:
        throw new Error(`unknown step ${s.op}`);
    }
  }
  return result;
}

for (const name of readdirSync(scenarioDir).filter((f) => f.endsWith(".json"))) {
  // To 1e-5 relative to the value (and absolute below 1): world positions of a few hundred
  // units have a float spacing above 1e-5, and the IK's trigonometry (the platform's libm
  // natively, Rust's in wasm) may round the last bit differently.
  test(`scenario ${name}: wasm in Node matches native to 1e-5`, () => {
    const path = `${scenarioDir}${name}`;
    const steps = JSON.parse(readFileSync(path, "utf8")).steps;
    const expected = native(path);
    const actual = wasm(steps);
    assert.equal(actual.samples.length, expected.samples.length);
    let worst = 0;
    expected.samples.forEach((sample, s) => {
      sample.bones.forEach((bone, b) => {
        bone.forEach((value, k) => {
          const difference = Math.abs(value - actual.samples[s].bones[b][k]) / Math.max(1, Math.abs(value));
          worst = Math.max(worst, difference);
        });
      });
    });
    assert.ok(worst <= 1e-5, `largest relative difference ${worst}`);
    assert.deepEqual(actual.events, expected.events);
  });
}
