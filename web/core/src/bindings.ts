// The shape shared by the wasm builds. The WebGPU and WebGL2 builds export the same API,
// so the WebGPU editor build's generated types describe either; the player's builds
// export the same minus the editor's parts.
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
  EditorTransform,
  EditorTransformProps,
  Gpu,
  Project,
} from "../dist/wasm/webgpu/gelenk.js";

/** "webgpu": the default build; "webgl": the WebGL2 fallback build. */
export type Flavor = "webgpu" | "webgl";

/**
 * "player": loads and plays documents, what a page with players downloads; "editor": adds
 * the editor's document API, the mesh tools and the benchmarks.
 */
export type Build = "player" | "editor";

/** The API of an editor build, without its module initialisers. */
export type EditorApi = Omit<typeof Wasm, "default" | "initSync">;

/** What only the editor builds export. */
export const EDITOR_ONLY = [
  "Editor",
  "generateMesh",
  "generateMeshFromAlpha",
  "autoWeights",
  "exportRuntime",
  "importSpine",
  "IkBench",
  "ClothBench",
  "SkinningBench",
] as const;

/** The API of a player build. */
export type PlayerApi = Omit<EditorApi, (typeof EDITOR_ONLY)[number]>;

/** A loaded core: the wasm module's exports plus its memory, for zero-copy reads. */
export interface Core<Api extends PlayerApi = PlayerApi> {
  readonly flavor: Flavor;
  readonly build: Build;
  readonly wasm: Api;
  readonly memory: WebAssembly.Memory;
}

/** A loaded editor build. */
export type EditorCore = Core<EditorApi>;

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
