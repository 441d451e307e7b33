// Browser entry: picks the wasm build the browser can draw with and loads it.
import type { Build, Core, EditorApi, EditorCore, Flavor, Gpu, PlayerApi } from "./bindings.js";

export * from "./bindings.js";
export { decodeImages } from "./images.js";

/** True when the browser offers a WebGPU adapter (the default build needs one). */
export async function hasWebGpu(): Promise<boolean> {
  const gpu = (navigator as Navigator & { gpu?: { requestAdapter(): Promise<unknown> } }).gpu;
  if (!gpu) return false;
  try {
    return (await gpu.requestAdapter()) !== null;
  } catch {
    return false;
  }
}

const loaded = new Map<string, Promise<Core | EditorCore>>();
/** The flavor picked for calls without one: the adapter is asked once per page. */
let picked: Promise<Flavor> | undefined;

function pick(flavor: Flavor | undefined): Promise<Flavor> {
  if (flavor) return Promise.resolve(flavor);
  picked ??= hasWebGpu().then((ok): Flavor => (ok ? "webgpu" : "webgl"));
  return picked;
}

/**
 * Loads the player's core (loading and playing only) once per page. Without a flavor it
 * takes WebGPU when the browser has an adapter and otherwise the WebGL2 build, which is
 * only downloaded in that case.
 */
export async function loadCore(flavor?: Flavor): Promise<Core> {
  return load("player", await pick(flavor));
}

/** Loads the editor's core (the player's plus the editor's document API, mesh tools and benchmarks) once per page. */
export async function loadEditorCore(flavor?: Flavor): Promise<EditorCore> {
  return load("editor", await pick(flavor)) as Promise<EditorCore>;
}

function load(build: Build, flavor: Flavor): Promise<Core | EditorCore> {
  const key = `${build}/${flavor}`;
  let core = loaded.get(key);
  if (!core) {
    core = importBuild(build, flavor);
    loaded.set(key, core);
  }
  return core;
}

async function importBuild(build: Build, flavor: Flavor): Promise<Core | EditorCore> {
  // Literal paths, so bundlers see every build and emit each as its own chunk.
  if (build === "editor") {
    const module =
      flavor === "webgpu"
        ? await import("../dist/wasm/webgpu/gelenk.js")
        : await import("../dist/wasm/webgl/gelenk.js");
    const { memory } = await module.default();
    const wasm: EditorApi = module;
    return { flavor, build, wasm, memory };
  }
  const module =
    flavor === "webgpu"
      ? await import("../dist/wasm/player-webgpu/gelenk.js")
      : await import("../dist/wasm/player-webgl/gelenk.js");
  const { memory } = await module.default();
  const wasm: PlayerApi = module;
  return { flavor, build, wasm, memory };
}

const gpus = new Map<Core, Promise<Gpu>>();

/**
 * The page's GPU for a core: one device (and one set of pipelines) per page and wasm
 * build, shared by every canvas (`gpu.createRenderer(canvas)`). On WebGL2 it draws on
 * one hidden canvas and copies each frame into the renderer's canvas, so a page never
 * needs more than one WebGL context. A failed start is not cached: the next call tries
 * again.
 */
export function sharedGpu(core: Core): Promise<Gpu> {
  let gpu = gpus.get(core);
  if (!gpu) {
    gpu = core.wasm.Gpu.create();
    gpus.set(core, gpu);
    gpu.catch(() => gpus.delete(core));
  }
  return gpu;
}
