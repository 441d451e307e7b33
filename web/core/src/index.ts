// Browser entry: picks the wasm build the browser can draw with and loads it.
import type { Core, CoreApi, Flavor, Gpu } from "./bindings.js";

export * from "./bindings.js";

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

const loaded = new Map<Flavor, Promise<Core>>();
/** The flavor picked for calls without one: the adapter is asked once per page. */
let picked: Promise<Flavor> | undefined;

/**
 * Loads the core once per page. Without a flavor it takes WebGPU when the browser has
 * an adapter and otherwise the WebGL2 build, which is only downloaded in that case.
 */
export function loadCore(flavor?: Flavor): Promise<Core> {
  let pick: Promise<Flavor>;
  if (flavor) pick = Promise.resolve(flavor);
  else {
    picked ??= hasWebGpu().then((ok): Flavor => (ok ? "webgpu" : "webgl"));
    pick = picked;
  }
  return pick.then((f) => {
    let core = loaded.get(f);
    if (!core) {
      core = importFlavor(f);
      loaded.set(f, core);
    }
    return core;
  });
}

async function importFlavor(flavor: Flavor): Promise<Core> {
  // Literal paths, so bundlers see both builds and emit each as its own chunk.
  const module =
    flavor === "webgpu" ? await import("../dist/wasm/webgpu/gelenk.js") : await import("../dist/wasm/webgl/gelenk.js");
  const { memory } = await module.default();
  const wasm: CoreApi = module;
  return { flavor, wasm, memory };
}

const gpus = new Map<Flavor, Promise<Gpu>>();

/**
 * The page's GPU for a core: one device (and one set of pipelines) per page and wasm
 * build, shared by every canvas (`gpu.createRenderer(canvas)`). On WebGL2 it draws on
 * one hidden canvas and copies each frame into the renderer's canvas, so a page never
 * needs more than one WebGL context. A failed start is not cached: the next call tries
 * again.
 */
export function sharedGpu(core: Core): Promise<Gpu> {
  let gpu = gpus.get(core.flavor);
  if (!gpu) {
    gpu = core.wasm.Gpu.create();
    gpus.set(core.flavor, gpu);
    gpu.catch(() => gpus.delete(core.flavor));
  }
  return gpu;
}
