// Node entry: loads the core synchronously from disk, for tests, scripts and pipelines.
// Rendering needs a browser (or the native CLI); everything else works here.
import { readFileSync } from "node:fs";
import * as wasm from "../dist/wasm/webgpu/gelenk.js";
import type { EditorCore } from "./bindings.js";

export * from "./bindings.js";

let core: EditorCore | undefined;

/** The editor build (WebGPU flavour: nothing here draws), which has every API. */
export function loadCoreNode(): EditorCore {
  if (!core) {
    const bytes = readFileSync(new URL("../dist/wasm/webgpu/gelenk_bg.wasm", import.meta.url));
    const exports = wasm.initSync({ module: bytes });
    core = { flavor: "webgpu", build: "editor", wasm, memory: exports.memory };
  }
  return core;
}
