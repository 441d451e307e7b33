// Node entry: loads the core synchronously from disk, for tests, scripts and pipelines.
// Rendering needs a browser (or the native CLI); everything else works here.
import { readFileSync } from "node:fs";
import * as wasm from "../dist/wasm/webgpu/gelenk.js";
import type { Core } from "./bindings.js";

export * from "./bindings.js";

let core: Core | undefined;

export function loadCoreNode(): Core {
  if (!core) {
    const bytes = readFileSync(new URL("../dist/wasm/webgpu/gelenk_bg.wasm", import.meta.url));
    const exports = wasm.initSync({ module: bytes });
    core = { flavor: "webgpu", wasm, memory: exports.memory };
  }
  return core;
}
