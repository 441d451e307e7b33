// The shape shared by both wasm builds (WebGPU and WebGL2): they export the same API,
// so the WebGPU build's generated types describe either.
import type * as Wasm from "../dist/wasm/webgpu/gelenk.js";

export type {
  CanvasRenderer,
  Character,
  Editor,
  EditorBone,
  EditorChange,
  EditorHistory,
  EditorIk,
  EditorImage,
  EditorSlot,
  Gpu,
  Project,
} from "../dist/wasm/webgpu/gelenk.js";

/** "webgpu": the default build; "webgl": the WebGL2 fallback build. */
export type Flavor = "webgpu" | "webgl";

/** The API of a wasm build, without its module initialisers. */
export type CoreApi = Omit<typeof Wasm, "default" | "initSync">;

/** A loaded core: the wasm module's exports plus its memory, for zero-copy reads. */
export interface Core {
  readonly flavor: Flavor;
  readonly wasm: CoreApi;
  readonly memory: WebAssembly.Memory;
}

/**
 * The character's world transforms, viewed straight in wasm memory: 6 floats per bone
 * (a, b, c, d, x, y). The view is only valid until the next call into wasm (memory may
 * grow), so read it right away.
 */
export function worldTransforms(core: Core, character: Wasm.Character): Float32Array {
  return new Float32Array(core.memory.buffer, character.worldTransformsPtr(), character.worldTransformsLen());
}

/** A bone's world transform as {a, b, c, d, x, y}, or undefined for an unknown bone. */
export function boneWorld(
  core: Core,
  project: Wasm.Project,
  character: Wasm.Character,
  bone: string,
): { a: number; b: number; c: number; d: number; x: number; y: number } | undefined {
  const index = project.boneNames().indexOf(bone);
  if (index < 0) return undefined;
  const m = worldTransforms(core, character).subarray(index * 6, index * 6 + 6);
  return { a: m[0], b: m[1], c: m[2], d: m[3], x: m[4], y: m[5] };
}

/** Counts of live GPU objects of one `Gpu` (see `Gpu.liveResources()`). */
export interface LiveResources {
  /** `CanvasRenderer`s not yet freed. */
  renderers: number;
  /** Canvas surfaces (WebGPU: one per renderer; WebGL2 draws all on one shared canvas: 0). */
  surfaces: number;
  /** Projects whose images are on the GPU (shared by every renderer of the project). */
  imageSets: number;
  textures: number;
  textureBytes: number;
}
