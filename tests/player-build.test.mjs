// @ts-check
// The player's wasm build (what pages with players download) exports the editor build's
// API minus the editor's parts, and plays the demo's files by itself.
import assert from "node:assert/strict";
import { readFileSync } from "node:fs";
import { test } from "node:test";
import { EDITOR_ONLY, loadCoreNode } from "@gelenk/core/node";

const wasmDir = new URL("../web/core/dist/wasm/", import.meta.url);

test("the player build exports the editor build's API minus EDITOR_ONLY", async () => {
  const editor = Object.keys(await import(new URL("webgpu/gelenk.js", wasmDir).href));
  const player = Object.keys(await import(new URL("player-webgpu/gelenk.js", wasmDir).href));
  /** @type {readonly string[]} */
  const editorOnly = EDITOR_ONLY;
  for (const name of editorOnly) assert.ok(editor.includes(name), `the editor build exports ${name}`);
  assert.deepEqual([...player].sort(), editor.filter((name) => !editorOnly.includes(name)).sort());
});

test("the player build plays the demo's files exactly as the editor build does", async () => {
  const wasm = await import(new URL("player-webgpu/gelenk.js", wasmDir).href);
  const { memory } = wasm.initSync({ module: readFileSync(new URL("player-webgpu/gelenk_bg.wasm", wasmDir)) });
  const editor = loadCoreNode();
  for (const file of ["hero.gelenk", "hero.runtime.gelenk"]) {
    const bytes = readFileSync(new URL(`../public/demo/${file}`, import.meta.url));
    /** @type {Float32Array[]} */
    const poses = [];
    for (const [api, buffer] of [
      [wasm, () => memory.buffer],
      [editor.wasm, () => editor.memory.buffer],
    ]) {
      const project = api.Project.load(bytes);
      const character = new api.Character(project);
      character.setAnimation("walk", true);
      character.advance(0.37);
      character.update();
      poses.push(new Float32Array(buffer(), character.worldTransformsPtr(), character.worldTransformsLen()).slice());
      character.free();
      project.free();
    }
    assert.ok(poses[0].length > 0);
    assert.deepEqual(poses[0], poses[1], file);
  }
  assert.throws(() => wasm.Project.load(new Uint8Array([1, 2, 3])), /./);
});
